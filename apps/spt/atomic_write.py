"""Atomic file writes for the study's scripts (plot_spt.py, plot_sweep.py, make_viewer.py): a unique
temporary in the target's folder (created with O_EXCL, so a planted link is never followed and two
writers never share it), then a rename; the temporary is removed when anything fails."""
import os
import tempfile


def write_with(path, write, suffix=".tmp"):
    """Calls write(tmp_path) for a fresh temporary next to `path`, then renames it onto `path`."""
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), prefix=os.path.basename(path) + ".",
                               suffix=suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise
