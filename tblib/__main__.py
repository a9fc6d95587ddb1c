"""Command line: ``python -m tblib figures --out DIR`` writes every reproduced thesis figure;
``python -m tblib lab-setup`` prepares JupyterLab for the apps (:mod:`tblib.labserver`)."""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

#: Resolutions the figures may be written at (dots per inch): 100000 would need ~10^11 pixels.
DPI_RANGE = (10, 1200)


def figures(out: pathlib.Path, only: list[str] | None, dpi: int) -> int:
    import matplotlib

    matplotlib.use("Agg")  # no screen needed; chosen here, never for the notebooks
    import matplotlib.pyplot as plt

    from . import plots

    available = plots.all_figures()
    wanted = only or list(available)
    unknown = [number for number in wanted if number not in available]
    if unknown:
        print(f"unknown figure number(s): {', '.join(unknown)}; available: {', '.join(available)}",
              file=sys.stderr)
        return 2
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        print(f"cannot make the folder --out {out}: {error.strerror}", file=sys.stderr)
        return 2
    for number in wanted:
        start = time.perf_counter()
        fig = available[number]()
        path = out / f"figure_{number}.png"
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        print(f"{path}  ({time.perf_counter() - start:.2f} s)")
    return 0


def lab_setup(parser: argparse.ArgumentParser, prefix: pathlib.Path) -> int:
    from . import labserver

    try:
        path = labserver.enable(prefix)
    except (ValueError, OSError) as error:
        parser.error(f"--prefix: {error}")
    print(f"tblib.labserver enabled for the Jupyter servers of {prefix} (wrote {path})")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tblib",
        description="tblib: train–bridge dynamic interaction (W. Wolswijk, TU Delft 2021, reproduced).")
    commands = parser.add_subparsers(dest="command", required=True)
    drawing = commands.add_parser(
        "figures", help="write the reproduced thesis figures as PNG files",
        description="Write Figs 2-1, 2-2 and 3-1 … 3-14 of the thesis as PNG files named figure_<number>.png, "
                    "computed by tblib with the same plotting functions the notebooks use. "
                    "Speeds, masses and distances the thesis does not state are those of "
                    "tblib.studies.THESIS_STUDIES.")
    drawing.add_argument("--out", type=pathlib.Path, required=True, help="folder to write into (created if needed)")
    drawing.add_argument("--only", nargs="+", metavar="NUMBER", help="only these figures, e.g. --only 3-1 3-9")
    drawing.add_argument("--dpi", type=int, default=110,
                         help=f"resolution of the PNG files, {DPI_RANGE[0]} … {DPI_RANGE[1]} (default 110)")
    lab = commands.add_parser(
        "lab-setup", help="enable the course's Jupyter server extension (kernel messages without Nagle's delay)",
        description="Enable tblib.labserver for every Jupyter server of this environment: kernel "
                    "messages reach the browser without Nagle's delay (up to 40 ms a slider move).")
    lab.add_argument("--prefix", type=pathlib.Path, default=pathlib.Path(sys.prefix),
                     help="the Python environment to set up (default: this one, %(default)s)")
    args = parser.parse_args(argv)
    if args.command == "lab-setup":
        return lab_setup(lab, args.prefix)
    if not DPI_RANGE[0] <= args.dpi <= DPI_RANGE[1]:
        drawing.error(f"--dpi must lie in {DPI_RANGE[0]} … {DPI_RANGE[1]}, got {args.dpi}")
    if args.out.exists() and not args.out.is_dir():
        drawing.error(f"--out must name a folder, but {args.out} is a file")
    return figures(args.out, args.only, args.dpi)


if __name__ == "__main__":
    sys.exit(main())
