#!/usr/bin/env python3
"""Every file a packaged crate embeds (`include_str!` / `include_bytes!` with a literal path) is
in that crate's package: the one way a crate that builds here fails to build from crates.io
without a full `cargo package` verification (which CI leaves out for time; run
`cargo package --workspace --exclude cspace-python` before a publish).

    python3 .ci/package_includes.py        # from the workspace root; exit 1 on a missing file
"""

import json
import os
import re
import subprocess
import sys

INCLUDE = re.compile(r'include_(?:str|bytes)!\(\s*"([^"]+)"\s*\)')


def main():
    meta = json.loads(subprocess.run(
        ["cargo", "metadata", "--no-deps", "--format-version", "1"],
        check=True, capture_output=True, text=True).stdout)
    missing, checked = [], 0
    for pkg in meta["packages"]:
        if pkg["name"] == "cspace-python":  # built by maturin, not published
            continue
        root = os.path.dirname(pkg["manifest_path"])
        listed = set(subprocess.run(
            ["cargo", "package", "-p", pkg["name"], "--list", "--allow-dirty"],
            check=True, capture_output=True, text=True).stdout.split())
        for rel in sorted(listed):
            if not rel.endswith(".rs"):
                continue
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                text = f.read()
            for target in INCLUDE.findall(text):
                embedded = os.path.normpath(os.path.join(os.path.dirname(rel), target))
                checked += 1
                if embedded not in listed:
                    missing.append(f"{pkg['name']}: {rel} embeds {target} ({embedded}), "
                                   "which is not in the package")
    for m in missing:
        print(m, file=sys.stderr)
    print(f"{checked} embedded files checked, {len(missing)} missing from their packages")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
