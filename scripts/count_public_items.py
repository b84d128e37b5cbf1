#!/usr/bin/env python3
"""Counts the library's public items as `cargo doc` shows them.

Run `cargo doc --no-deps -p chaingrasp` first, then `scripts/count_public_items.py [DOC_DIR]`
(default `target/doc/chaingrasp`). Counts the items of the "all items" page (structs, enums,
functions, type aliases, constants, traits, macros), the public modules, the root page's
re-exports, and of these what lies outside `stages` (the lower level): items whose page is not
under `stages/`, the root's re-exports and the modules outside `stages`.
"""
import glob
import os
import re
import sys


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    doc = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "target", "doc", "chaingrasp")
    items = re.findall(r'<li><a href="([^"]+)">([^<]+)</a></li>',
                       open(os.path.join(doc, "all.html"), encoding="utf-8").read())
    root = open(os.path.join(doc, "index.html"), encoding="utf-8").read()
    reexports = root.count('<code>pub use ')
    modules = [os.path.relpath(os.path.dirname(p), doc)
               for p in glob.glob(os.path.join(doc, "**", "index.html"), recursive=True)]
    modules = [m for m in modules if m != "."]
    outside_items = [p for p, _ in items if not p.startswith("stages/")]
    outside_modules = [m for m in modules if not m.startswith("stages/")]
    print(f"items (all items page): {len(items)}")
    print(f"public modules: {len(modules)}")
    print(f"root re-exports: {reexports}")
    print(f"outside stages: {len(outside_items)} items + {reexports} re-exports + "
          f"{len(outside_modules)} modules = {len(outside_items) + reexports + len(outside_modules)}")


if __name__ == "__main__":
    main()
