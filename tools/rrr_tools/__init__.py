"""The Python side of rrr_control: what the tools in tools/ share.

  common    finding the generated LCM types, decoding our channels, CSV
            columns with units, the arm's drawn points as the messages give them
  lcm_json  JSON Schemas derived from the LCM types (units from the .lcm
            comments) and the JSON form of a message (MCAP, Foxglove)

The scripts in tools/ (lcmlog_to_csv, lcmlog_to_mcap, plot_run,
viewer_layouts, foxglove_bridge) are entry points over this package; they
read messages and know nothing of the loop.
"""
import os
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # tools/
_VENV = os.path.join(os.path.dirname(_ROOT), ".venv")


def _run_under_project_venv():
    """A tool started directly (tools/plot_run.py: its shebang finds the first
    python3 on PATH, which lacks lcm, numpy and matplotlib) is started again
    under the project's .venv/bin/python, when that exists and is not the one
    running. Importing this package does it, before any third-party import."""
    again = os.environ.pop("RRR_TOOLS_REEXEC", None)  # set by the exec below: never twice
    python = os.path.join(_VENV, "bin", "python")
    main = getattr(sys.modules.get("__main__"), "__file__", None)
    if again or not main or not os.path.exists(python):
        return
    if os.path.dirname(os.path.realpath(main)) != os.path.realpath(_ROOT):
        return  # imported by a test or by another program: leave it alone
    if os.path.realpath(sys.prefix) == os.path.realpath(_VENV):
        return
    os.environ["RRR_TOOLS_REEXEC"] = "1"
    os.execv(python, [python, main, *sys.argv[1:]])


_run_under_project_venv()
