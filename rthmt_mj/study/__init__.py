"""Studies as code: a registered study (a scenario, comparison or campaign plus its analysis)
writes results/NAME/result.json stamped with the code version, the dependency versions and
its inputs' hashes; marked blocks of the Markdown are rendered from those files; a check says
which results are older than the code and inputs they depend on. Imports the rooms below it
(it runs what the CLI runs) and, lazily, the checkout's ``studies`` package, which holds the
studies themselves."""
from .registry import Study, find, registered
from .stamp import stamp, stale_reasons
from .results import load_result, result_path, run_study
from .render import blocks_in, render_file, render_all

__all__ = ["Study", "find", "registered", "stamp", "stale_reasons", "load_result",
           "result_path", "run_study", "blocks_in", "render_file", "render_all"]
