"""The command line's sub-commands: each module adds its own (register(commands)) and does its
work through the library (cmd_*); __main__.py parses and dispatches. Argument helpers the
commands share are in common.py."""
