"""Exceptions that the CLI turns into one clear line and a non-zero exit, and the exit codes.

Exit codes (docs/reference/exit-codes.md):

    0    completed: the run (every run of a campaign or comparison) ended as planned
    1    an internal error: a bug (the only case that may print a traceback)
    2    bad input: a scenario, deck, campaign, symbol file or option was refused; nothing
         was written (argparse's usage errors are 2 as well)
    3-5  `rthmt bridge` only: lost connection, FEM fault, late steps (rthmt_mj.bridge.client)
    6    tripped: the rig's safety stopped the run (drives off); the recording is complete
    7    failed: the run could not go on (a fault in the simulation, the twin's ADS server
         died, no numerical side ever connected); summary.json says why. For `rthmt sweep` and
         `rthmt compare`: at least one run failed (each run's outcome is in the table)
    8    `rthmt design` only: a line of the design check failed (a warning exits 0)
    130  interrupted (SIGINT/SIGTERM): finished work is kept, the run's summary says so
"""

EXIT_COMPLETED = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_TRIPPED = 6
EXIT_FAILED = 7
EXIT_DESIGN_FAILED = 8
EXIT_STUDY_STALE = 9  # `rthmt study check`: a result older than its code/inputs, or a doc block
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 141  # stdout's reader closed the pipe (`| head`): 128 + SIGPIPE, quietly
OUTCOME_EXIT = {"completed": EXIT_COMPLETED, "tripped": EXIT_TRIPPED, "failed": EXIT_FAILED,
                "interrupted": EXIT_INTERRUPTED}


def outcome_exit_code(outcome: str) -> int:
    """The exit code of a run's outcome (an unknown outcome counts as failed)."""
    return OUTCOME_EXIT.get(outcome, EXIT_FAILED)


class RthmtError(Exception):
    """Base class: an error a user can act on (bad input unless a subclass says otherwise)."""

    exit_code = EXIT_BAD_INPUT


class ConfigError(RthmtError):
    """Bad scenario or parameter input; the message names the file and key or line."""

    def __init__(self, message: str, source: str | None = None, key: str | None = None):
        self.source = source
        self.key = key
        where = ""
        if source:
            where += f"{source}: "
        if key:
            where += f"key '{key}': "
        super().__init__(where + message)


class RunFailed(RthmtError):
    """A run that started and could not go on; its folder holds summary.json saying why."""

    exit_code = EXIT_FAILED
