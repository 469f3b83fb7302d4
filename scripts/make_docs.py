"""Regenerate docs/CSV.md from the column declarations beside each figure's builder."""
import pathlib

from glidecli.datadict import csv_markdown

path = pathlib.Path(__file__).resolve().parent.parent / "docs" / "CSV.md"
path.write_text(csv_markdown(), encoding="utf-8")
print(path)
