"""``lincoulomb cache info|clear``: the persistent cache of compiled functions (`lincoulomb.core.cache`)."""

from ..core import cache
from ..core.output import dumps
from ..core.text import one_line

NAME = "cache"


def add_parser(sub):
    p = sub.add_parser(NAME, help="show or empty the cache of compiled functions",
                       description="lincoulomb keeps the C libraries it compiles from CasADi functions in the "
                                   "user's cache directory ($LINCOULOMB_CACHE_DIR overrides it; "
                                   "LINCOULOMB_NO_CACHE=1 or `lincoulomb --no-cache` turns it off), so later runs "
                                   "load them instead of compiling again. `info` shows where it is and what it "
                                   "holds, `clear` removes its entries and its notes (the seconds each design took to check and "
                                   "report, which order `-j` runs), and nothing else.")
    p.add_argument("action", choices=("info", "clear"))
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args):
    if args.action == "clear":
        removed = cache.clear()
        print(f"removed {removed} compiled function{'s' if removed != 1 else ''} and the notes from "
              f"{one_line(cache.directory())}")
        return 0
    info = cache.info()
    if args.json:
        print(dumps({"directory": str(info.directory), "enabled": info.enabled, "entries": info.entries,
                     "bytes": info.bytes, "max_bytes": cache.MAX_BYTES}))
    else:
        state = "on" if info.enabled else "off (LINCOULOMB_NO_CACHE)"
        print(f"cache of compiled functions: {one_line(info.directory)} ({state}); {info.entries} entries, "
              f"{info.bytes / 1e6:.3g} MB of at most {cache.MAX_BYTES / 1e6:.3g} MB")
    return 0
