"""Shared helpers for mast's plotting steps: read the CSVs a run wrote, save figures.

Run with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: figures go to files
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(folder, name):
    """Returns {column: [value, ...]} of folder/name: floats, except in text columns (a
    parameter's name, a window's role), whose values stay strings."""
    path = os.path.join(folder, name)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}: empty CSV")
    header, body = rows[0], rows[1:]
    out = {}
    for i, h in enumerate(header):
        column = [r[i] for r in body]
        try:
            out[h] = [float(v) for v in column]
        except ValueError:
            out[h] = column
    return out


FIGURE_FORMATS = ("png", "pdf", "svg")


def figure_formats():
    """The formats to draw, from MAST_FIGURE_FORMATS ("png,pdf,svg"; default "png"), which
    `mast run --figure-formats` sets. PNG always comes first: the reports embed it."""
    text = os.environ.get("MAST_FIGURE_FORMATS", "png")
    formats = ["png"]
    for f in text.split(","):
        if f not in FIGURE_FORMATS:
            sys.exit(f"MAST_FIGURE_FORMATS={text!r}: {f!r} is not one of {', '.join(FIGURE_FORMATS)}")
        if f not in formats:
            formats.append(f)
    return formats


def save(fig, folder, name):
    """Writes the figure, name.png at 130 dpi and beside it name.pdf and name.svg when asked
    (figure_formats), each through a temporary file so a killed plot leaves no half image."""
    stem = name.rsplit(".", 1)[0]
    for fmt in figure_formats():
        file = stem + "." + fmt
        path = os.path.join(folder, file)
        tmp = os.path.join(folder, "." + file + ".tmp")
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format=fmt)
        os.replace(tmp, path)
    plt.close(fig)


def folder_argument():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit(f"usage: {sys.argv[0]} RESULTS_FOLDER")
    return sys.argv[1]
