"""A deterministic parser of the 16 skill phrasings: a line of words -> skill calls.

"take the spoon out of the green drawer" -> pick_up(spoon, green_drawer). A line may hold several
actions joined by "then", "and" or ";" when the next part starts with a skill verb; "it" is the
previous call's object. Objects are matched by their names as words (`green_drawer` = "green
drawer"), by a unique last word ("the drawer" when there is one drawer) or by a unique type.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

# Verb phrasings, longest first within a skill; matched at word boundaries, earliest wins.
VERB_PHRASES: dict[str, tuple[str, ...]] = {
    "turn_on": ("turn on", "switch on", "power on", "start"),
    "turn_off": ("turn off", "switch off", "power off"),
    "open": ("pull open", "open"),
    "close": ("push shut", "close", "shut"),
    "pick_up": (
        "pick up",
        "take out",
        "take off",
        "lift up",
        "remove",
        "unstack",
        "retrieve",
        "pick",
        "take",
        "grab",
        "grasp",
        "lift",
        "get",
    ),
    "put_down": (
        "put down",
        "put back",
        "set down",
        "place",
        "put",
        "set",
        "drop",
        "stack",
        "store",
        "return",
        "insert",
        "cover",
        "lay",
    ),
    "fold": ("fold",),
    "wipe": ("wipe", "clean", "scrub"),
    "scrunch": ("scrunch", "crumple", "crush"),
    "stir": ("stir", "mix"),
    "push": ("push", "shove"),
    "slide": ("slide",),
    "press": ("press", "push the button"),
    "pull": ("pull", "drag"),
    "pour": ("pour", "empty"),
    "lean": ("lean", "prop"),
}
_SPLIT = re.compile(r"\s*(?:;|,?\s*\band then\b|,?\s*\bthen\b|,?\s*\band\b|,|\.)\s*")
_FILLER = re.compile(
    r"^(?:(?:step\s*)?\d+\s*[.):]?|[-*•]|first|next|finally|now|then|please|robot|lastly)\s+"
)
_WITH_FIRST = ("wipe", "stir")  # "wipe the table with the towel": the towel is the object


@dataclass(frozen=True)
class PhraseCall:
    """A skill call read from words."""

    verb: str
    object: str | None
    target: str | None


class PhraseError(ValueError):
    """Words that are not a skill call; `kind` is parse_error or unknown_object."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


_PARTICLE = re.compile(r"\b(turn|switch|power) ((?:[a-z0-9]+ ){1,4}?)(on|off)\b")


def _words(text: str) -> str:
    text = text.lower().replace("_", " ").replace("-", " ")
    text = " ".join(re.sub(r"[^a-z0-9 ]+", " ", text).split())
    text = _PARTICLE.sub(r"\1 \3 \2", text)  # "turn the lamp off" -> "turn off the lamp"
    return " ".join(re.sub(r"\busing\b", "with", text).split())


class ObjectIndex:
    """Names of a task's objects as word sequences, with unique last words and types as aliases."""

    def __init__(self, objects: dict[str, str]) -> None:
        self.aliases: dict[str, str | None] = {}
        for name in sorted(objects):
            self.aliases[_words(name)] = name
        extra: dict[str, set[str]] = {}
        for name, kind in sorted(objects.items()):
            for alias in {_words(name).split()[-1], _words(kind)}:
                extra.setdefault(alias, set()).add(name)
        for alias, names in sorted(extra.items()):
            if alias in self.aliases:
                continue
            self.aliases[alias] = next(iter(names)) if len(names) == 1 else None

    def find(self, text: str) -> list[tuple[int, str, str]]:
        """(word position, object name, matched words) of every mention, left to right."""
        tokens = text.split()
        out: list[tuple[int, str, str]] = []
        i = 0
        longest = max((len(a.split()) for a in self.aliases), default=1)
        while i < len(tokens):
            for size in range(min(longest, len(tokens) - i), 0, -1):
                phrase = " ".join(tokens[i : i + size])
                if phrase in self.aliases:
                    name = self.aliases[phrase]
                    if name is None:
                        raise PhraseError("unknown_object", f"'{phrase}' is ambiguous")
                    out.append((i, name, phrase))
                    i += size
                    break
            else:
                i += 1
        return out


def _verb(text: str) -> tuple[str, int, int] | None:
    """The earliest verb phrasing: (skill, its first word index, the word index after it)."""
    best: tuple[int, int, str, int] | None = None
    for verb, phrases in VERB_PHRASES.items():
        for phrase in phrases:
            m = re.search(rf"\b{phrase}\b", text)
            if m is None:
                continue
            start = len(text[: m.start()].split())
            key = (start, -len(phrase.split()), verb, start + len(phrase.split()))
            if best is None or key[:2] < best[:2]:
                best = key
    if best is None:
        return None
    return best[2], best[0], best[3]


_NUMBERING = re.compile(r"^\s*(?:(?:step\s*)?\d+\s*[.):-]|[-*•])\s*", re.IGNORECASE)


def _segments(text: str) -> list[str]:
    """Split a line into actions where a connector is followed by a skill verb."""
    text = _NUMBERING.sub("", text)
    parts = [p for p in _SPLIT.split(_words_keep_punct(text)) if p.strip()]
    out: list[str] = []
    for part in parts:
        words = _words(part)
        if not words:
            continue
        found = _verb(_strip_filler(words))
        if out and (found is None or found[1] > 0):
            out[-1] = f"{out[-1]} {words}"
        else:
            out.append(words)
    return out


def _words_keep_punct(text: str) -> str:
    return text.lower().replace("_", " ").replace("-", " ")


def _strip_filler(words: str) -> str:
    previous = None
    while previous != words:
        previous = words
        words = _FILLER.sub("", words)
    return words


def _roles(verb: str, words: str, mentions: list[tuple[int, str, str]]) -> PhraseCall:
    names = [m[1] for m in mentions]
    with_pos = words.split().index("with") if "with" in words.split() else None
    if with_pos is not None and len(names) >= 2:
        tool = next((n for pos, n, _ in mentions if pos > with_pos), None)
        other = next((n for pos, n, _ in mentions if pos < with_pos), None)
        if tool and other and (verb in _WITH_FIRST or verb == "put_down"):
            return PhraseCall(verb, tool, other)
    obj = names[0]
    rest = [n for n in names[1:] if n != obj]
    return PhraseCall(verb, obj, rest[-1] if rest else None)


def parse_line(text: str, index: ObjectIndex, previous: str | None = None) -> list[PhraseCall]:
    """The skill calls of one line of words; PhraseError when it is not one."""
    calls: list[PhraseCall] = []
    last = previous
    for segment in _segments(text):
        words = _strip_filler(segment)
        found = _verb(words)
        if found is None:
            raise PhraseError("parse_error", f"no skill verb in {segment!r}")
        verb, _, after = found
        tail = " ".join(words.split()[after:])
        if last is not None:
            tail = re.sub(r"\b(it|them)\b", _words(last), tail)
        mentions = index.find(tail)
        if not mentions:
            raise PhraseError("unknown_object", f"no known object in {segment!r}")
        call = _roles(verb, tail, mentions)
        calls.append(call)
        last = call.object
    if not calls:
        raise PhraseError("parse_error", f"no action in {text!r}")
    return calls
