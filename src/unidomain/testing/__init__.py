"""Test doubles: a fake OpenAI-compatible server and the scripted LLM backend."""
