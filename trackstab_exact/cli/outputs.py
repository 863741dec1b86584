"""The output files of the subcommands: rows written as CSV (:data:`RecordTable`) and the
check, before any computation, that every output path given can be written (and an image's
format is one matplotlib writes)."""

from __future__ import annotations

import os

from trackstab_exact.results import RecordRows

#: the rows the subcommands write (:class:`~trackstab_exact.results.RecordRows`)
RecordTable = RecordRows


#: output options checked before the computation: argument name → kind ("file": any file,
#: "image": a file whose extension matplotlib writes, "folder": a folder, made when missing);
#: a subcommand sets its own with ``set_defaults(outputs=...)``
OUTPUTS = {"csv": "file", "plot": "image"}


def check_output_paths(args, outputs: dict | None = None) -> None:
    """Refuse at once (before a long computation) an output file that cannot be written, or an
    image whose format is not known, in one line naming the option; ``outputs`` as
    :data:`OUTPUTS` (default: the subcommand's)."""
    for dest, kind in (outputs if outputs is not None else getattr(args, "outputs", OUTPUTS)).items():
        path = getattr(args, dest, None)
        if not path or (kind == "folder" and "://" in str(path)):
            continue
        opt = f"--{dest.replace('_', '-')}"
        if kind == "folder":
            if os.path.exists(path) and not os.path.isdir(path):
                raise ValueError(f"{opt} {path}: is a file, not a folder")
            existing = os.path.abspath(path)
            while not os.path.isdir(existing):
                existing = os.path.dirname(existing)
            _check_writable_folder(opt, path, existing)
            continue
        folder = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            raise ValueError(f"{opt} {path}: the folder {folder} does not exist")
        if kind == "image":
            _check_image_format(opt, path)
        if os.path.isdir(path):
            raise ValueError(f"{opt} {path}: is a folder, not a file name")
        _check_writable_file(opt, path)


def _check_image_format(opt: str, path) -> None:
    from matplotlib.figure import Figure

    formats = Figure().canvas.get_supported_filetypes()
    ext = os.path.splitext(str(path))[1].lstrip(".").lower()
    if ext not in formats:
        raise ValueError(f"{opt} {path}: " + (f"unknown image format '{ext}'" if ext else "no file extension")
                         + f"; give one of {', '.join('.' + f for f in sorted(formats))}")


def _check_writable_file(opt: str, path) -> None:
    """Open ``path`` for writing without changing it (a new file is removed again)."""
    try:
        if os.path.exists(path):
            with open(path, "a"):
                pass
        else:
            with open(path, "x"):
                pass
            os.remove(path)
    except OSError as e:
        raise ValueError(f"{opt} {path}: cannot be written ({e.strerror or e})") from None


def _check_writable_folder(opt: str, path, folder) -> None:
    import tempfile

    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        raise ValueError(f"{opt} {path}: cannot be written in {folder} ({e.strerror or e})") from None
