"""Every command block of the READMEs marked `<!-- tested-command -->` runs as
written: the fenced block that follows the mark is given to bash verbatim,
in a folder of its own under the build tree that looks like the repository
root (the source entries linked in, and a build/ whose entries link to the
build tree's, so what a command writes under build/ stays in that folder),
and must exit 0 within the timeout without changing the source tree's
`git status`. LCM stays off unless a block names a URL: LCM_DEFAULT_URL
is removed from the commands' environment, as are the tests' own paths.
A block that reads `out/run.lcmlog` without writing it (the live replay)
runs in a folder where the block that writes it (LCM's file:// provider)
ran first; a block that starts with tools/netns_run.sh is skipped only where
namespaces cannot be made at all (netns_run.sh exits 77).
Run by CTest through pytest (py_test_readme_commands)."""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.abspath(os.environ.get("RRR_BUILD_DIR", os.path.join(ROOT, "build")))
MARK = "<!-- tested-command -->"
# The marked blocks take 0.2-12 s each on this machine (the longest: a 2 s
# offline run, then the CSV, plots and MCAP made from its log); 60 s leaves
# room for a loaded CI machine. Blocks that take longer than 30 s are not marked.
TIMEOUT_S = 60


def readme_files():
    """Every README.md of the source tree (not the build trees, the
    virtualenv or git's own folder), in a fixed order."""
    found = []
    for d, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(x for x in dirs if not x.startswith((".", "build", "out")))
        if "README.md" in files:
            found.append(os.path.join(d, "README.md"))
    return found


def marked_blocks(path):
    """(line of the mark, block text) for each marked block of one file. A
    mark that is not followed by a fenced block is an error, so that a
    command meant to be tested cannot drop out of the test unseen."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks = []
    for i, line in enumerate(lines):
        if line.strip() != MARK:
            continue
        j = i + 1
        if j >= len(lines) or not lines[j].startswith("```"):
            raise ValueError(f"{path}:{i + 1}: {MARK} is not followed by a fenced block")
        k = j + 1
        while k < len(lines) and not lines[k].startswith("```"):
            k += 1
        if k == len(lines):
            raise ValueError(f"{path}:{j + 1}: fenced block never closed")
        blocks.append((i + 1, "\n".join(lines[j + 1:k]) + "\n"))
    return blocks


BLOCKS = [(os.path.relpath(p, ROOT), line, text) for p in readme_files() for line, text in marked_blocks(p)]


def git_status():
    r = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=all"],
                       capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else None


def repository_like(folder):
    """A folder whose entries are the repository root's, linked, except
    build/: a real folder whose entries link to the build tree's."""
    for name in os.listdir(ROOT):
        if name in (".git", "build", "out") or name.startswith("build"):
            continue
        os.symlink(os.path.join(ROOT, name), os.path.join(folder, name))
    os.mkdir(os.path.join(folder, "build"))
    for name in os.listdir(BUILD):
        os.symlink(os.path.join(BUILD, name), os.path.join(folder, "build", name))


LOG = "out/run.lcmlog"
LOG_WRITER = "file://$PWD/out/run.lcmlog?mode=w"


def prepare(text, folder, env):
    """What a block needs before it runs as written: the log it replays
    (written by the README's own file:// block, in the same folder), and
    namespaces for a block that runs in one (else a skip, with the reason)."""
    if text.startswith("tools/netns_run.sh"):
        r = subprocess.run([os.path.join(ROOT, "tools", "netns_run.sh"), "true"], capture_output=True, text=True)
        if r.returncode == 77:
            pytest.skip(f"no network namespaces here: {r.stderr.strip()}")
    if LOG in text and LOG_WRITER not in text:
        writers = [(f, n, t) for f, n, t in BLOCKS if LOG_WRITER in t]
        assert len(writers) == 1, f"{len(writers)} marked blocks write {LOG}, expected 1"
        f, n, t = writers[0]
        r = subprocess.run(["bash", "-euo", "pipefail", "-c", t], cwd=folder, env=env,
                           capture_output=True, text=True, timeout=TIMEOUT_S)
        assert r.returncode == 0 and os.path.getsize(os.path.join(folder, LOG)) > 0, \
            f"{f}:{n} (writing {LOG} first): exit {r.returncode}\n{r.stderr[-2000:]}"


def test_the_readmes_mark_the_commands_this_test_runs():
    # The blocks of rrr_model and of rrr_control must be found, so that this
    # test cannot pass by finding nothing.
    files = {f for f, _, _ in BLOCKS}
    assert os.path.join("tools", "README.md") in files
    assert os.path.join("controller", "README.md") in files
    commands = "".join(text for _, _, text in BLOCKS)
    assert "build/bin/rrr_model" in commands and "build/bin/rrr_control" in commands
    # The live replay, and the block that writes the log it replays.
    assert "plot_run.py --live" in commands and LOG_WRITER in commands


@pytest.mark.parametrize(("readme", "line", "text"), BLOCKS, ids=[f"{f}:{n}" for f, n, _ in BLOCKS])
def test_a_marked_readme_block_runs_as_written(readme, line, text, tmp_path):
    repository_like(str(tmp_path))
    # As a user would run them: no LCM URL (LCM stays off unless the block
    # names one), and no test-only paths (the tools find build/ themselves).
    env = {k: v for k, v in os.environ.items() if k not in ("LCM_DEFAULT_URL", "RRR_LCM_TYPES", "RRR_BUILD_DIR")}
    before = git_status()
    prepare(text, str(tmp_path), env)
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=TIMEOUT_S)
    assert r.returncode == 0, (f"{readme}:{line}: exit {r.returncode}\n{text}\n"
                               f"stdout (end): {r.stdout[-2000:]}\nstderr (end): {r.stderr[-2000:]}")
    assert git_status() == before, f"{readme}:{line}: the block changed the source tree"
