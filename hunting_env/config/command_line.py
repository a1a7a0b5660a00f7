"""The project's command-line conventions, shared by every ``hunting-env`` command.

A user mistake (a bad option, an unknown scenario, an output folder that cannot be written) ends
with one line on stderr, ``hunting-env <command>: error: <what was wrong and what is allowed>``,
and exit status 2; ``--help`` gives the usage. The same holds when a command runs as
``python -m <module>``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import NoReturn

USER_ERROR = 2
"""Exit status of a user mistake (argparse's)."""


class DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows an option's default in ``--help``; an empty one (``None``, ``""``, ``[]``) reads
    "none", unless the option's help says itself what happens when it is not given."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        empty = action.default is None or action.default == "" or action.default == []
        if empty and action.option_strings and action.help is not None:
            return action.help if "(default:" in action.help else f"{action.help} (default: none)"
        return super()._get_help_string(action)


class CommandParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line, with the defaults in ``--help``.

    ``prog`` names the command as a user types it: ``"hunting-env reproduce"`` for the
    subcommands, ``"python -m hunting_env.training.ablate"`` for the scripts that are not.
    """

    def __init__(self, prog: str, description: str | None = None, **kwargs) -> None:
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(prog=prog, description=description, **kwargs)

    def add_output_folder(self, flag: str = "--out", **kwargs) -> None:
        """An option naming the command's output folder, checked as it is parsed
        (:func:`output_folder`): a folder that cannot be written is a one-line usage error
        before any work is done, in every command alike."""
        self.add_argument(flag, type=folder_type(flag), **kwargs)

    def error(self, message: str) -> NoReturn:
        """Print ``<prog>: error: message`` and exit with status 2 (argparse's "argument
        --out: " before a message that names its option itself is left out)."""
        option, _, rest = message.removeprefix("argument ").partition(": ")
        if message.startswith("argument ") and rest.startswith(option):
            message = rest
        self.exit(USER_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def fail(prog: str, message: object) -> int:
    """Report a user mistake found after parsing; returns the exit status to return."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    return USER_ERROR


def folder_type(flag: str):
    """An argparse ``type`` for the output folder ``flag``: the path as given, once
    :func:`output_folder` finds it writable."""

    def folder(path: str) -> str:
        try:
            output_folder(path, flag)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return path

    return folder


def output_folder(path: str | os.PathLike, flag: str = "--out") -> Path:
    """Check, before any work is done, that ``path`` can be made and written in; raises
    ``ValueError`` naming ``flag``, the path and the reason. Nothing is created here: the
    folder is made when the first result is written, so a rejected command leaves none."""
    folder = Path(path)
    if not str(path).strip():
        raise ValueError(f"{flag} is empty: name a folder")
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    reason = None
    if not existing.is_dir():
        reason = f"{existing} is a file, not a folder"
    elif not os.access(existing, os.W_OK | os.X_OK):
        reason = f"{existing} is not writable"
    else:  # os.access trusts the permission bits, which root and /proc-like trees ignore
        try:
            if existing == folder:
                with tempfile.TemporaryFile(dir=folder):
                    pass
            else:  # the folder is to be made inside ``existing``: try making one there
                with tempfile.TemporaryDirectory(dir=existing):
                    pass
        except OSError as exc:
            reason = f"{'no file' if existing == folder else 'no folder'} can be made in "
            reason += f"{existing}: {exc.strerror or exc}"
    if reason is not None:
        raise ValueError(f"{flag} {str(path)!r}: cannot write there ({reason})")
    return folder


def field_docstrings(cls: type) -> dict[str, str]:
    """The docstring under each annotated field of a dataclass, by field name: the help of the
    command-line option of that name, so that the option's help is written once."""
    import ast
    import inspect
    import textwrap

    body = ast.parse(textwrap.dedent(inspect.getsource(cls))).body[0].body
    docs = {}
    for field_node, doc_node in zip(body, body[1:]):
        if (
            isinstance(field_node, ast.AnnAssign)
            and isinstance(field_node.target, ast.Name)
            and isinstance(doc_node, ast.Expr)
            and isinstance(doc_node.value, ast.Constant)
            and isinstance(doc_node.value.value, str)
        ):
            docs[field_node.target.id] = " ".join(doc_node.value.value.split())
    return docs


def add_dataclass_options(parser: argparse.ArgumentParser, cls: type) -> None:
    """One option per field of the dataclass ``cls``: ``--field-name`` with the field's default,
    its docstring as help, and its type (``bool`` as ``--x/--no-x``, ``list[int]`` as several
    integers, ``int``, ``float`` or ``str``; a field ``out`` is an output folder, checked as it is
    parsed: :func:`folder_type`)."""
    import dataclasses

    helps = field_docstrings(cls)
    kinds = {"int": int, "float": float, "str": str}
    for spec in dataclasses.fields(cls):
        flag, help = f"--{spec.name.replace('_', '-')}", helps[spec.name]
        kind = spec.type if isinstance(spec.type, str) else spec.type.__name__
        if kind == "bool":
            parser.add_argument(
                flag, action=argparse.BooleanOptionalAction, default=spec.default, help=help
            )
        elif kind == "list[int]":
            parser.add_argument(flag, type=int, nargs="+", default=[], help=help)
        elif kind == "list[str]":  # once per value: --set A=1 --set B=2
            parser.add_argument(flag, action="append", default=[], metavar="FIELD=VALUE", help=help)
        elif spec.name == "out":  # the output folder, checked as it is parsed
            parser.add_argument(flag, type=folder_type(flag), default=spec.default, help=help)
        else:
            parser.add_argument(flag, type=kinds[kind], default=spec.default, help=help)


def config_changes(settings: list[str]) -> dict:
    """``--set FIELD=VALUE`` options as ``HuntingConfig`` changes, each value read as YAML."""
    import yaml

    changes = {}
    for setting in settings:
        name, sep, value = setting.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--set {setting!r}: expected FIELD=VALUE")
        if name in changes:
            raise ValueError(f"--set {name} is given twice; allowed: once per field")
        try:
            changes[name] = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            where = getattr(exc, "problem", None) or "not a YAML value"
            raise ValueError(
                f"--set {setting!r}: the value is not YAML ({where}); allowed: a number, a "
                "word, true/false, or a list such as [1, 2]"
            ) from None
    return changes
