"""Generated blocks in the project's documents: text between a begin and an end marker is
rewritten by the script that owns it, and everything outside the markers is left alone."""

from pathlib import Path


def replace_block(
    path: Path, begin: str, end: str, body: str, heading: str = None, anchor: str = "## Reading the tables"
):
    """Rewrites the text between `begin` and `end` in `path` with `body`. A block not yet in the
    document is added before the line `anchor`, under `heading` when one is given."""
    text = path.read_text()
    block = f"{begin}\n{body}\n{end}"
    if begin in text:
        head, rest = text.split(begin, 1)
        text = head + block + rest.split(end, 1)[1]
    else:
        head, rest = text.split(anchor, 1)
        text = head + (f"{heading}\n\n" if heading else "") + block + "\n\n" + anchor + rest
    path.write_text(text)
