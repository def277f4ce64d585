"""Executes a notebook headless and writes it with its outputs; fails on the first cell that
raises (CI runs the study notebook this way so that it never rots).

    python crates/python/examples/run_notebook.py IN.ipynb OUT.ipynb

Needs nbclient, nbformat and ipykernel (the kernel is this interpreter's).
"""

import sys
import time

import nbclient
import nbformat


def main(source: str, target: str) -> None:
    nb = nbformat.read(source, as_version=4)
    started = time.perf_counter()
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3").execute()
    nbformat.write(nb, target)
    figures = sum(
        "image/png" in out.get("data", {})
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.outputs
    )
    print(f"{source}: {len(nb.cells)} cells, {figures} figures, "
          f"{time.perf_counter() - started:.1f} s; written to {target}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
