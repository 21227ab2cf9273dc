"""Name normalization: tokens, compound splitting, stems, synonyms, negation words and antonyms.

Learned domains name one thing many ways (`on_table`, `ontable`, `on-table`, `OnTable`,
`is_on_table`). A name becomes a `NameKey`: the set of its concepts plus a negation flag, so
that `handempty`, `hand_free` and `gripper_empty` share a key and `is_open` / `is_closed`
(or `locked` / `unlocked`) are recognised as opposites. The lexicon is deliberately general
(robot and household vocabulary), not tuned to any one data set.
"""

from __future__ import annotations

import enum
import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

from unidomain.domains.words import pairs, table, words

# The lexicon lives in word tables (domains/words/*.toml), one file per table.
STOPWORDS = words("stopwords")
WEAK = words("weak_words")
NEGATIONS = words("negations")
PHRASES: dict[tuple[str, ...], str] = {
    tuple(phrase.split()): concept for phrase, concept in table("phrases")["phrases"].items()
}
_CONCEPTS: dict[str, tuple[str, ...]] = {
    c: tuple(ws) for c, ws in table("concepts")["concepts"].items()
}
SYNONYMS: dict[str, str] = {w: c for c, ws in _CONCEPTS.items() for w in ws}
ANTONYMS = pairs("antonyms")
CONVERSES = pairs("converses")
_BASE_WORDS = frozenset(
    set(SYNONYMS)
    | set(_CONCEPTS)
    | {w for pair in ANTONYMS for w in pair}
    | STOPWORDS
    | WEAK
    | NEGATIONS
    | words("compound_words")
)


class Relation(str, enum.Enum):
    """How two names relate once normalized."""

    EQUAL = "equal"  # same concepts, same polarity
    NEGATED = "negated"  # same concepts, one negated
    COMPLEMENT = "complement"  # one is the negation of the other's antonym (unfolded / flat)
    CONVERSE = "converse"  # a converse pair separates them (on / under): swapped arguments
    ANTONYM = "antonym"  # an antonym pair separates them
    SUBSET = "subset"  # one's concepts strictly contain the other's
    OVERLAP = "overlap"  # share concepts, both have extra ones
    DISJOINT = "disjoint"  # nothing in common


@dataclass(frozen=True)
class NameKey:
    """A normalized name: its concepts (order-free) and whether it is negated."""

    concepts: frozenset[str]
    negated: bool = False

    def __str__(self) -> str:
        body = "+".join(sorted(self.concepts))
        return f"not:{body}" if self.negated else body


_CAMEL = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")
_SPLIT = re.compile(r"[^A-Za-z0-9]+")
_RUNS = re.compile(r"[A-Za-z]+|[0-9]+")


def written_apart(names: Iterable[str], shortest: int = 2) -> frozenset[str]:
    """Words of `shortest` letters or more that appear separated in some of these names: they
    help split run-together names (`getleft` once `get_right` is seen)."""
    words: set[str] = set()
    for name in names:
        toks = raw_tokens(name)
        if len(toks) > 1:
            words.update(t for t in toks if len(t) >= shortest)
    return frozenset(words)


def raw_tokens(name: str) -> list[str]:
    """Split a name at separators, digits and camelCase humps; lowercase. A number written
    onto a word (`part1`) is a token of its own; one after a separator (`on_table_2`, a
    uniqueness suffix) is dropped."""
    name = name.lstrip("?")
    parts: list[str] = []
    for chunk in _SPLIT.split(name):
        for k, run in enumerate(_RUNS.findall(chunk)):
            if run.isdigit():
                if k > 0:
                    parts.append(run)
                continue
            parts.extend(p.lower() for p in _CAMEL.split(run) if p)
    return parts


def base_word(word: str) -> bool:
    """Whether the normalizer knows a word on its own (robot vocabulary, function words)."""
    return word in _BASE_WORDS


def segment(token: str, vocab: Iterable[str] = ()) -> list[str]:
    """Split a run-together compound (`ontable` -> on, table) into known words, if possible.

    Dynamic programming over the fewest pieces; every piece must be a known word of two or
    more letters, or a single letter `vocab` lists. A token that is itself known, or cannot
    be split, is returned whole.
    """
    words = _BASE_WORDS | frozenset(vocab)
    if token in words or len(token) < 4:
        return [token]
    return list(_segment_cached(token, frozenset(w for w in vocab if w not in _BASE_WORDS)))


@lru_cache(maxsize=65536)
def _segment_cached(token: str, extra: frozenset[str]) -> tuple[str, ...]:
    words = _BASE_WORDS | extra
    n = len(token)
    best: list[tuple[str, ...] | None] = [None] * (n + 1)
    best[0] = ()
    for end in range(1, n + 1):
        for start in range(max(0, end - 16), end):
            prev = best[start]
            piece = token[start:end]
            if prev is None or piece not in words:
                continue
            if len(piece) == 1 and piece not in extra:
                continue  # a letter only where the vocabulary names it (`sum_y` -> `sumy`)
            cand = (*prev, piece)
            cur = best[end]
            if cur is None or len(cand) < len(cur):
                best[end] = cand
    found = best[n]
    return found if found is not None and len(found) > 1 else (token,)


_DIRECTIONS = words("directions")


def _direction(word: str) -> str | None:
    """The direction a -ward(s) word names (leftward, upwards), not `toward`, `forward`."""
    base = word.removesuffix("s")
    direction = base.removesuffix("ward")
    return direction if direction != base and direction in _DIRECTIONS else None


def stem(word: str) -> str:
    """A light stemmer: known words map directly, else strip -ing, -ed, -en, -s (restoring an
    -e)."""
    if word in SYNONYMS or word in _BASE_WORDS:
        return word
    candidates: list[str] = []
    if word.endswith("ing") and len(word) > 5:
        base = word[:-3]
        candidates += [base, base + "e"]
        if len(base) > 2 and base[-1] == base[-2]:
            candidates.append(base[:-1])
    if word.endswith("ied") and len(word) > 4:
        candidates.append(word[:-3] + "y")
    if word.endswith("ed") and len(word) > 4:
        base = word[:-2]
        candidates += [base, word[:-1]]
        if len(base) > 2 and base[-1] == base[-2]:
            candidates.append(base[:-1])
    if word.endswith("en") and len(word) > 5:  # past participles: shaken, frozen, broken
        candidates += [word[:-2], word[:-1]]
    if word.endswith("es") and len(word) > 4:
        candidates.append(word[:-2])
    if word.endswith("s") and not word.endswith("ss") and len(word) > 3:
        candidates.append(word[:-1])
    known = (c for c in candidates if c in SYNONYMS or c in _BASE_WORDS)
    return _direction(word) or next(known, candidates[0] if candidates else word)


def _apply_phrases(tokens: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(tokens):
        for length in (3, 2):
            run = tuple(tokens[i : i + length])
            if len(run) == length and run in PHRASES:
                out.append(PHRASES[run])
                i += length
                break
        else:
            out.append(tokens[i])
            i += 1
    return out


def tokens(name: str, vocab: Iterable[str] = ()) -> list[str]:
    """Lowercase word tokens of a name, compounds split (`OnTable`, `on-table`, `ontable`)."""
    vocab = tuple(vocab)
    out: list[str] = []
    for tok in raw_tokens(name):
        out.extend(segment(tok, vocab))
    return out


def name_key(name: str, vocab: Iterable[str] = ()) -> NameKey:
    """The normalized key of a name: concepts after phrases, stems and synonyms, plus negation."""
    words, negated = _concept_words(name, _frozen(vocab))
    return NameKey(frozenset(words), negated)


def concept_words(name: str, vocab: Iterable[str] = ()) -> tuple[dict[str, frozenset[str]], bool]:
    """Each concept of a name's key with the words of the name that gave it (`loaded_van`:
    full <- loaded, van <- van), for looking the words up elsewhere; and whether the name is
    negated (as in its `name_key`)."""
    words, negated = _concept_words(name, _frozen(vocab))
    return dict(words), negated


def forget_names() -> None:
    """Drop the remembered name keys (each holds its vocabulary alive: fusion forgets them
    at every node, whose vocabulary is new, so memory stays bounded over 10,000 nodes)."""
    _concept_words.cache_clear()


def _frozen(vocab: Iterable[str]) -> frozenset[str]:
    return vocab if isinstance(vocab, frozenset) else frozenset(vocab)


# Fusion asks about the same names with the same vocabulary over and over (a frozenset hashes
# once); the answer is shared, so callers copy before changing it.
@lru_cache(maxsize=1 << 15)
def _concept_words(name: str, vocab: frozenset[str]) -> tuple[dict[str, frozenset[str]], bool]:
    toks = _apply_phrases(tokens(name, vocab))
    negated = False
    words: dict[str, set[str]] = {}
    for tok in toks:
        if tok in NEGATIONS:
            negated = not negated
            continue
        surface = tok
        if tok.startswith("un") and len(tok) > 4 and tok not in SYNONYMS:
            rest = stem(tok[2:])
            if rest in SYNONYMS or rest in _BASE_WORDS:
                negated = not negated
                tok = surface = rest
        word = stem(tok)
        if word in STOPWORDS or word in WEAK:
            continue
        words.setdefault(SYNONYMS.get(word, word), set()).add(surface)
    if not words:  # a name of only weak words (`robot`) keeps them
        for t in toks:
            if t not in NEGATIONS:
                words.setdefault(SYNONYMS.get(stem(t), stem(t)), set()).add(t)
    return {c: frozenset(w) for c, w in words.items()}, negated


def relation(a: NameKey, b: NameKey) -> Relation:
    """How two normalized names relate."""
    if a.concepts == b.concepts:
        return Relation.EQUAL if a.negated == b.negated else Relation.NEGATED
    only_a, only_b = a.concepts - b.concepts, b.concepts - a.concepts
    pairs = [frozenset((x, y)) for x in only_a for y in only_b]
    if a.negated != b.negated and any(p in ANTONYMS for p in pairs):
        return _negated_antonym(only_a, only_b) if a.negated else _negated_antonym(only_b, only_a)
    if a.negated == b.negated and len(only_a) == 1 and len(only_b) == 1 and pairs[0] in CONVERSES:
        return Relation.CONVERSE
    if any(p in ANTONYMS for p in pairs):
        return Relation.ANTONYM
    # "not x" against "x y": the negation of nearly the same name; when each side has two or
    # more words of its own (ball+lte+total / not above+orb+total) the names say different
    # things, one of them negated, and nothing certain follows
    if a.negated != b.negated and (a.concepts & b.concepts) and min(len(only_a), len(only_b)) < 2:
        return Relation.NEGATED
    if not only_a or not only_b:
        return Relation.SUBSET
    if a.concepts & b.concepts:
        return Relation.OVERLAP
    return Relation.DISJOINT


def _negated_antonym(neg: frozenset[str], pos: frozenset[str]) -> Relation:
    """Extra concepts of a negated name (`neg`) and of a plain one (`pos`) with an antonym pair
    between them: "not x" is "y" (x, y antonyms), so the pair cancels and the rest decides."""
    x, y = next((x, y) for x in sorted(neg) for y in sorted(pos) if frozenset((x, y)) in ANTONYMS)
    rest_neg, rest_pos = neg - {x}, pos - {y}
    if any(frozenset((u, v)) in ANTONYMS for u in rest_neg for v in rest_pos):
        return Relation.ANTONYM
    if not rest_neg or not rest_pos:
        return Relation.COMPLEMENT
    return Relation.OVERLAP


def humanize(name: str) -> str:
    """A name as words for embedding: `robotHandEmpty` -> `robot hand empty`."""
    return " ".join(raw_tokens(name)) or name
