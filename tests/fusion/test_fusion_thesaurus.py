"""WordNet's lemmas (judges/structural/thesaurus.py): which tokens are words, how run-together
tokens split."""

from __future__ import annotations

from pathlib import Path

import pytest

from unidomain.errors import InputError
from unidomain.fusion.judges.structural.thesaurus import load_thesaurus, read_thesaurus

# name -> (words, [(pointer symbol, target name)]): a tiny noun WordNet
_NOUNS = {
    "vehicle": (["vehicle"], []),
    "motor": (["motor_vehicle"], [("@", "vehicle")]),
    "truck": (["truck", "motortruck"], [("@", "motor")]),
    "lorry": (["lorry", "camion"], [("@", "truck")]),
    "craft": (["craft"], []),
    "aircraft": (["aircraft"], [("@", "craft")]),
    "airplane": (["airplane", "aeroplane", "plane"], [("@", "aircraft")]),
}


def _write_wordnet(folder: Path, newline: str) -> None:
    """WordNet database files for _NOUNS; offsets count bytes with "\\n" line ends, so a
    copy written with "\\r\\n" has offsets that no longer are byte positions."""
    folder.mkdir(parents=True)
    header = "  1 a license line\n"
    names = list(_NOUNS)

    def line(name: str, offsets: dict[str, int]) -> str:
        words, links = _NOUNS[name]
        ws = " ".join(f"{w} 0" for w in words)
        ps = " ".join(f"{sym} {offsets[t]:08d} n 0000" for sym, t in links)
        return f"{offsets[name]:08d} 06 n {len(words):02x} {ws} {len(links):03d} {ps} | gloss\n"

    offsets = dict.fromkeys(names, 0)
    at = len(header)
    for name in names:
        offsets[name] = at
        at += len(line(name, offsets))
    data = header + "".join(line(n, offsets) for n in names)
    (folder / "data.noun").write_bytes(data.replace("\n", newline).encode())
    index = {w: offsets[n] for n in names for w in _NOUNS[n][0]}
    rows = [f"{w} n 1 0 1 0 {off:08d}\n" for w, off in sorted(index.items())]
    (folder / "index.noun").write_text(header + "".join(rows))
    for pos in ("verb", "adj"):
        (folder / f"index.{pos}").write_text(header)
        (folder / f"data.{pos}").write_text(header)
    (folder / "noun.exc").write_text("lorries lorry\n")


@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_a_small_wordnet_knows_its_words_and_their_inflections(
    tmp_path: Path, newline: str
) -> None:
    folder = tmp_path / "wordnet-9.9"
    _write_wordnet(folder, newline)
    th = read_thesaurus(folder)
    assert th.version == "wordnet-9.9"
    assert th.known("truck") and th.known("motortruck") and th.known("lorries")
    assert th.known("trucks")  # the noun rules of WordNet's lemmatizer
    assert not th.known("zeppelin") and not th.known("at")
    assert th.pieces("lorrytruck") == ("lorry", "truck")
    assert th.pieces("truck") == ()  # a word is no run-together token


def test_a_folder_that_is_not_wordnet_is_an_input_error(tmp_path: Path) -> None:
    (tmp_path / "index.noun").write_text("truck n x\n")
    with pytest.raises(InputError, match="not a WordNet database folder"):
        read_thesaurus(tmp_path)


def test_the_installed_wordnet() -> None:
    th = load_thesaurus()
    assert th.known("lorry") and th.known("beverage") and th.known("decant")
    assert not th.known("at") and not th.known("zzyzx")  # short and unknown words


@pytest.mark.parametrize(
    ("token", "pieces"),
    [("coatup", ("coat", "up")), ("spraystarboard", ("spray", "starboard")),
     ("haverockanalysis", ("have", "rock", "analysis")), ("planet", ()), ("zzyzxqq", ())],
)  # fmt: skip
def test_wordnet_splits_run_together_tokens(token: str, pieces: tuple[str, ...]) -> None:
    """Fewest WordNet words, then the longest shortest one; a WordNet word stays whole."""
    assert load_thesaurus().pieces(token) == pieces
