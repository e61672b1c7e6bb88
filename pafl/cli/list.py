"""``pafl-list``: every registry with its entries and their parameters (plugins included)."""

from __future__ import annotations

import inspect

import pafl.components  # noqa: F401  (registers the built-in entries)
from pafl.cli.common import report_error
from pafl.registry import ALL, RegistryError, load_plugins


def describe() -> str:
    load_plugins()  # the installed plugins' entries beside the built-ins
    lines = []
    for kind, reg in ALL.items():
        lines.append(f"{kind}:")
        names = reg.names()
        if not names:
            lines.append("  (none registered)")
        for name in names:
            obj = reg.get(name)
            params = []
            for p, default in reg.parameters(name).items():
                if p in ("state",):
                    continue
                params.append(p if default is inspect.Parameter.empty else f"{p}={default!r}")
            para = (inspect.getdoc(obj) or "").split("\n\n")[0].replace("\n", " ")
            first = para.split(". ")[0].rstrip(".")
            lines.append(f"  {name}({', '.join(params)})" + (f"  -- {first}" if first else ""))
    return "\n".join(lines)


def main() -> None:
    try:
        text = describe()
    except RegistryError as e:  # a plugin that fails to import: one line, not its traceback
        raise report_error("pafl-list", e) from None
    print(text)


if __name__ == "__main__":
    main()
