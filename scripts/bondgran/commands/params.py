"""params: every scene parameter with its value (defaults, --config, --set) and meaning."""

from .. import scene
from .common import add_scene_arguments


def register(commands):
    params = commands.add_parser("params", help="list every scene parameter with its value "
                                                "and meaning")
    add_scene_arguments(params)
    params.set_defaults(func=cmd_params)


def cmd_params(args):
    """The parameters in effect (defaults, --config, --set), in TOML."""
    print(scene.to_toml(args.params), end="")
