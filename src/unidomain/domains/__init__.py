"""Domain folders on disk (DESIGN.md §3): PDDL, sidecar metadata, instruction and test problems."""

from unidomain.domains.folder import (
    DOMAIN_FILENAME,
    INSTRUCTION_FILENAME,
    TESTS_DIRNAME,
    DomainFolder,
    is_domain_folder,
    read_domain_folder,
    write_domain_folder,
)
from unidomain.domains.meta import (
    GROUPS,
    META_FILENAME,
    SKILLS,
    DomainMeta,
    OperatorInfo,
    PredicateInfo,
    Skill,
    read_meta,
    source_ref,
    write_meta,
)

__all__ = [
    "DOMAIN_FILENAME",
    "GROUPS",
    "INSTRUCTION_FILENAME",
    "META_FILENAME",
    "SKILLS",
    "TESTS_DIRNAME",
    "DomainFolder",
    "DomainMeta",
    "OperatorInfo",
    "PredicateInfo",
    "Skill",
    "is_domain_folder",
    "read_domain_folder",
    "read_meta",
    "source_ref",
    "write_domain_folder",
    "write_meta",
]
