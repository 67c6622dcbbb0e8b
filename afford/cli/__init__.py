"""The `afford` command line: a thin layer over the library, one module per command.

Exit codes: 0 success, 2 bad input (the message says where and what would be right),
1 internal fault. Subcommands are imported only when run, so `afford --help` stays fast.
"""

from __future__ import annotations

import importlib
import sys

import click

from afford.cli.common import SuggestingGroup, run_guarded

# command name -> "module:attribute" of a click command; one line per command module.
COMMANDS = {
    "demo": "afford.cli.cmd_demo:demo_command",
    "scenes": "afford.cli.cmd_scenes:scenes_command",
    "compile": "afford.cli.cmd_compile:compile_command",
    "check": "afford.cli.cmd_compile:check_command",
    "fmt": "afford.cli.cmd_fmt:fmt_command",
    "schema": "afford.cli.cmd_fmt:schema_command",
    "bench": "afford.cli.cmd_bench:bench_command",
    "viz": "afford.cli.cmd_viz:viz_group",
    "simulate": "afford.cli.cmd_simulate:simulate_command",
    "operator": "afford.cli.cmd_operator:operator_command",
    "intent": "afford.cli.cmd_intent:intent_group",
    "experiment": "afford.cli.cmd_experiment:experiment_command",
    "view": "afford.cli.cmd_view:view_command",
    "screenshot": "afford.cli.cmd_screenshot:screenshot_command",
    "plot": "afford.cli.cmd_plot:plot_command",
    "explain": "afford.cli.cmd_explain:explain_command",
    "run": "afford.cli.cmd_run:run_command",
    "send": "afford.cli.cmd_send:send_command",
}

HELP = {
    "demo": "Compile, draw, replay and run the experiment on the paper's kitchen.",
    "scenes": "List the scenes and recordings shipped with afford; --copy DIR copies them out.",
    "compile": "Compile a scene into generated/<scene>/ (graph, supervisor).",
    "check": "Validate scene files; write nothing.",
    "fmt": "Print a scene in YAML or the .afford syntax.",
    "schema": "Print the JSON Schema of the scene format.",
    "viz": "Export the affordance graph or the supervisor FSM as a picture or data.",
    "simulate": "Replay an operator recording through supervisor, fixtures and IK.",
    "operator": "Write a scripted operator recording of a task on any scene.",
    "intent": "Make datasets, train and evaluate intention classifiers.",
    "experiment": "Reproduce the paper's experiment on the simulated operator.",
    "bench": "Measure compile, tick, IK and intention timings.",
    "view": "Show a scene, a replay or a live run in the browser (3D viewer).",
    "screenshot": "Write a PNG of a viewer page, live or exported (headless Chromium).",
    "plot": "Plot a simulate log: states, distance to the fixture, intentions, trajectories.",
    "explain": "Say what a log's supervisor was in at a time T and what it waited for.",
    "run": "Drive a robot live at 100 Hz from a tracker, a recording or the viewer.",
    "send": "Send hand samples to `afford run --input udp://...` (an example tracker).",
}


class LazyGroup(SuggestingGroup):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        target = COMMANDS.get(name)
        if target is None:
            return None
        module, attr = target.split(":")
        return getattr(importlib.import_module(module), attr)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, HELP.get(name, "")) for name in COMMANDS]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="afford")
def cli() -> None:
    """afford: from a scene file to the supervisor of an assisted teleoperation system.

    \b
    Quick start: `afford demo` runs the main job on the paper's kitchen from any folder;
    `afford scenes` lists the scenes shipped with afford (`--copy DIR` copies them out).
    In a source checkout (scenes/ holds the kitchen):
      afford compile scenes/kitchen.yaml        # writes generated/kitchen/
      afford viz fsm export scenes/kitchen.yaml --format png -o fsm.png
      afford simulate scenes/kitchen.yaml \\
          --operator scenes/recordings/kitchen_operator.csv -o log.csv
      afford plot log.csv --scene scenes/kitchen.yaml -o log.png
      afford view scenes/kitchen.yaml --log log.csv    # 3D replay in the browser
      afford run scenes/kitchen.yaml --input viewer --robot sim --view

    Each command's --help explains it, with examples. Exit codes: 0 done,
    2 bad input (the message says FILE:LINE:COL), 1 an internal fault.
    """


def main(argv: list[str] | None = None) -> None:
    sys.exit(run_guarded(cli, argv))
