"""Online task planning: grounding passes, filtering, checks, solve, repair, plan to skills."""
