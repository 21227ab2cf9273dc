"""Settings of pretraining: loop sizes (K, theta, L), ablation switches and planner limits."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass

from unidomain.errors import InputError
from unidomain.planner import DEFAULT_OPTIMAL, MIN_TIME_S

ANSWER_FORMATS = ("auto", "json", "pddl")
DEFAULT_MIN_VALID_TESTS = 3

# Bump when the loop's behaviour changes, so that resumed batches redo their items.
LOOP_VERSION = 2


@dataclass(frozen=True)
class PretrainConfig:
    """How one atomic domain is learned; every default lives here and only here."""

    rounds: int = 5  # L: most rounds of test -> refine per demonstration
    tests: int = 5  # K: test problems asked for per round
    theta: float = 0.6  # a round passes when solved / valid tests >= theta
    # Fewer valid tests than this fails the round; None: 3, or K when K is smaller.
    min_valid_tests: int | None = None
    vision: bool = True  # proposal calls carry the two keyframe images (else the step index)
    revision: bool = True  # ablation --no-revision: D0 is used as it is
    solvability: bool = True  # ablation --no-solvability: no test problems, no planner
    verification: bool = True  # ablation --no-verification: no commonsense check of a plan
    closed_loop: bool = True  # ablation --no-closed-loop: one round, no refinement
    planner: str = DEFAULT_OPTIMAL
    planner_time_s: float = 10.0  # per test problem (the planner limits CPU time)
    planner_memory_mb: int = 2048
    log_excerpt_chars: int = 600  # planner log quoted to the refinement call, per test
    # None: one proposal per keyframe transition (the protocol); a number caps the calls by
    # thinning the keyframes evenly (first and last kept).
    max_keyframes: int | None = None
    # How stages ask for their answers: "json" (an object under a schema, turned into PDDL
    # by us), "pddl" (free text read leniently), or "auto" (json when the endpoint enforces
    # a schema). Either form of answer is read.
    answer_format: str = "auto"
    # Follow-up turns a stage may ask when an answer cannot be used (saying exactly why).
    followups: int = 1

    def __post_init__(self) -> None:
        if self.rounds < 1:
            raise InputError(f"--rounds must be at least 1, got {self.rounds}")
        if self.tests < 1:
            raise InputError(f"--tests must be at least 1, got {self.tests}")
        if not 0.0 <= self.theta <= 1.0:
            raise InputError(f"--theta must be between 0 and 1, got {self.theta}")
        if self.min_valid_tests is not None:
            if self.min_valid_tests < 1:
                raise InputError(
                    f"--min-valid-tests must be at least 1, got {self.min_valid_tests}"
                )
            if self.min_valid_tests > self.tests:
                raise InputError(
                    f"--min-valid-tests {self.min_valid_tests} is more than --tests "
                    f"{self.tests}: no round could ever pass"
                )
        if self.answer_format not in ANSWER_FORMATS:
            raise InputError(
                f"--answer-format: expected one of {', '.join(ANSWER_FORMATS)}, "
                f"got '{self.answer_format}'"
            )
        if self.followups < 0:
            raise InputError(f"followups must be 0 or more, got {self.followups}")
        if self.planner_time_s < MIN_TIME_S or self.planner_memory_mb <= 0:
            raise InputError(
                f"--planner-time must be at least {MIN_TIME_S:g} s and the memory limit positive"
            )
        from unidomain.planner.configs import get_config

        get_config(self.planner)  # an unknown search is an input error naming the choices
        if self.max_keyframes is not None and self.max_keyframes < 2:
            raise InputError(f"max_keyframes must be at least 2, got {self.max_keyframes}")

    @property
    def required_valid_tests(self) -> int:
        """Valid tests a round needs: the setting, else 3 (or K when fewer are asked for)."""
        if self.min_valid_tests is not None:
            return self.min_valid_tests
        return min(DEFAULT_MIN_VALID_TESTS, self.tests)

    @property
    def effective_rounds(self) -> int:
        """Rounds the loop may run: one without the closed loop."""
        return self.rounds if self.closed_loop else 1

    def to_json(self) -> dict[str, object]:
        """Every setting, for config.json and the resume key."""
        return {
            **asdict(self),
            "required_valid_tests": self.required_valid_tests,
            "loop_version": LOOP_VERSION,
        }

    def fingerprint(self) -> str:
        """Hash of every setting that changes a result."""
        data = json.dumps(self.to_json(), sort_keys=True)
        return hashlib.sha256(data.encode()).hexdigest()[:16]
