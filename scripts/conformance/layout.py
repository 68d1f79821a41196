"""The corpus folder the tests read (the one `MTLX_CORPUS` names):

    materialx-1.39.5/libraries   the checkout's data libraries
    materialx-1.39.5/resources   the checkout's documents (and whatever else
                                 its resources folder holds)
    materialx-1.39.5/LICENSE     MaterialX's licence (Apache-2.0), kept with
                                 its files
    golden/resources/...json     the answers, one file per document, at the
                                 document's path with `.json` for `.mtlx`

Each of the two folders is built beside its final place and then swapped in,
so an interrupted run leaves the previous corpus as it was.
"""

import shutil
import stat

from . import reference

SOURCE = f"materialx-{reference.VERSION}"
GOLDEN = "golden"
COPIED = ("libraries", "resources", "LICENSE")


class BadLayout(Exception):
    pass


def check_checkout(checkout):
    """A MaterialX checkout holds the three things copied."""
    missing = [name for name in COPIED if not (checkout / name).exists()]
    if missing:
        raise BadLayout(f"{checkout} is not a MaterialX checkout: no {', '.join(missing)}")


def library_files(folder):
    return {p.relative_to(folder).as_posix(): p for p in folder.rglob("*.mtlx")}


def check_libraries_match(checkout):
    """The answers are computed with the package's own data libraries; the
    tests read the checkout's. They must be the same definitions, or the
    answers would be about other libraries than those the tests load (a
    checkout of another tag, say)."""
    ours = library_files(checkout / "libraries")
    package = library_files(reference.package_libraries())
    only_checkout = sorted(set(ours) - set(package))
    only_package = sorted(set(package) - set(ours))
    differing = sorted(name for name in set(ours) & set(package) if not same_text(ours[name], package[name]))
    problems = (
        [f"only in the checkout: {n}" for n in only_checkout]
        + [f"only in the materialx package: {n}" for n in only_package]
        + [f"differs from the materialx package's: {n}" for n in differing]
    )
    if problems:
        shown = "\n  ".join(problems[:10]) + ("\n  ..." if len(problems) > 10 else "")
        raise BadLayout(
            f"the checkout's libraries are not those of materialx {reference.VERSION} "
            f"(check out the tag v{reference.VERSION}):\n  {shown}"
        )


def same_text(a, b):
    """Equal but for line endings (a checkout may have CRLF ones)."""
    return a.read_bytes().replace(b"\r\n", b"\n") == b.read_bytes().replace(b"\r\n", b"\n")


def check_apart(checkout, out):
    """Nothing about to be replaced may hold or sit inside the checkout, and
    the output may not be inside the checkout's copied folders."""
    for name in (SOURCE, GOLDEN):
        replaced = out / name
        if replaced == checkout or replaced in checkout.parents or checkout in replaced.parents:
            raise BadLayout(f"{out} would overwrite the checkout {checkout}: choose another output folder")
    for name in COPIED:
        copied = checkout / name
        if out == copied or copied in out.parents:
            raise BadLayout(f"{out} is inside the checkout's {name}: choose another output folder")


def staging(final):
    """An empty folder beside `final` to build it in."""
    partial = final.with_name(final.name + ".partial")
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir(parents=True)
    return partial


def swap_in(partial, final):
    """Replaces `final` with `partial`, the old one removed only once the
    new one is complete."""
    old = final.with_name(final.name + ".old")
    shutil.rmtree(old, ignore_errors=True)
    if final.exists():
        final.rename(old)
    partial.rename(final)
    shutil.rmtree(old, ignore_errors=True)


def copy_checkout(checkout, partial):
    """Copies the contents, not the permissions: a read-only source would
    otherwise give a copy the next run cannot replace."""
    for name in COPIED:
        source = checkout / name
        if source.is_dir():
            shutil.copytree(source, partial / name, copy_function=shutil.copyfile)
            for copied in (partial / name).rglob("*"):
                copied.chmod(copied.stat().st_mode | stat.S_IWUSR)
            (partial / name).chmod((partial / name).stat().st_mode | stat.S_IWUSR)
        else:
            shutil.copyfile(source, partial / name)


def documents(source):
    """The corpus documents: every `.mtlx` file under `resources`, by path."""
    return sorted((source / "resources").rglob("*.mtlx"), key=lambda p: p.relative_to(source).parts)


def golden_path(golden, source, document):
    return golden / document.relative_to(source).with_suffix(".json")
