"""The hostile-input corpus of issue 31, kept as a test: bad inputs, faults and
limits run through the CLI, each case asserting

  * the exit status (0 for a correct result, else 1, 2 or 4 as documented in
    docs/experiments.md, "Exit status"), and no signal;
  * for a refusal, one line `mapmaker: …` on stderr naming the cause (a
    fragment of it is given per case), and no C++ exception text;
  * an end within 10 s (MAPMAKER_HOSTILE_LIMIT_S overrides it);
  * no byte, mode or link changed outside the case's --out folder: every case
    runs in its own folder holding a user's files, symlink targets among them,
    which is snapshotted before and compared after.

The cases are generated from families (YAML structure, numbers per key,
sweeps, options, result folders, exports, limits, data tables), not listed by
hand, so that a new key or file joins them by a line.

usage: hostile_corpus.py MAPMAKER SOURCE_ROOT [NAME_FILTER]
"""
import hashlib
import os
import re
import resource
import shutil
import signal
import stat
import struct
import subprocess
import sys
import tempfile
import time

MAPMAKER, ROOT = sys.argv[1], sys.argv[2]
FILTER = sys.argv[3] if len(sys.argv) > 3 else ""
CL = os.path.join(ROOT, "data", "FFP10_wdipole_lensedCls.dat")
LIMIT_S = float(os.environ.get("MAPMAKER_HOSTILE_LIMIT_S", "10"))  # scripts/test-sanitized.sh: 40

TINY = f"""name: tiny
seed: 5
scan: {{nside: 32, polariser: fast, grid: {{lines: 24, passes: 2}}}}
sky: {{nside: 32, cl_file: {CL}}}
solver: {{lambda_t: 128}}
output: {{plots: false}}
"""
SWEPT = TINY + "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n"
CIRCLES = TINY.replace("grid: {lines: 24, passes: 2}", "type: small_circles")


class Case:
    def __init__(self, name, args, status, message=None, files=None, setup=None, env=None, fsize_kib=None,
                 stdout=None, one_line=True, ranks=1, sanitized=True):
        self.name, self.args, self.status, self.message = name, args, status, message
        self.files = files or {"tiny.yaml": TINY}
        self.setup, self.env, self.fsize_kib, self.stdout = setup, env or {}, fsize_kib, stdout
        self.one_line, self.ranks = one_line, ranks
        self.sanitized = sanitized  # False: skipped under scripts/test-sanitized.sh (MAPMAKER_SANITIZED)


# --- the user's files around each case, and their snapshot ---------------------

def user_files(d):
    """Files no command may touch: a precious file, one behind a symlink, a folder."""
    os.makedirs(os.path.join(d, "mine", "notes"))
    with open(os.path.join(d, "mine", "precious.txt"), "w") as f:
        f.write("a user's file\n")
    with open(os.path.join(d, "mine", "notes", "readme.md"), "w") as f:
        f.write("notes\n")


def snapshot(d, skip):
    state = {}
    for base, dirs, files in os.walk(d):
        rel = os.path.relpath(base, d)
        if rel.split(os.sep)[0] in skip:
            dirs[:] = []
            continue
        for name in dirs + files:
            p = os.path.join(base, name)
            r = os.path.relpath(p, d)
            if r.split(os.sep)[0] in skip:
                continue
            st = os.lstat(p)
            if stat.S_ISLNK(st.st_mode):
                state[r] = ("link", os.readlink(p))
            elif stat.S_ISREG(st.st_mode):
                with open(p, "rb") as f:
                    state[r] = ("file", st.st_mode, hashlib.sha256(f.read()).hexdigest())
            else:
                state[r] = ("other", st.st_mode)
    return state


# --- .npy and export helpers -----------------------------------------------------

def npy_header(descr, shape, major=1):
    shape_text = "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
    d = "{'descr': '%s', 'fortran_order': False, 'shape': %s, }" % (descr, shape_text)
    pad = 64 - (10 + len(d) + 1) % 64
    d = (d + " " * pad + "\n").encode()
    return b"\x93NUMPY" + bytes([major, 0]) + struct.pack("<H", len(d)) + d


def npy_data_offset(raw):
    return 10 + struct.unpack("<H", raw[8:10])[0]


def set_f8(path, index, value):
    with open(path, "r+b") as f:
        raw = f.read(128)
        f.seek(npy_data_offset(raw) + 8 * index)
        f.write(struct.pack("<d", value))


def set_i8(path, index, value):
    with open(path, "r+b") as f:
        raw = f.read(128)
        f.seek(npy_data_offset(raw) + 8 * index)
        f.write(struct.pack("<q", value))


def replace_header(path, header):
    with open(path, "rb") as f:
        raw = f.read()
    with open(path, "wb") as f:
        f.write(header + raw[npy_data_offset(raw):])


def edit_manifest(d, old, new):
    p = os.path.join(d, "ex", "manifest.yaml")
    with open(p) as f:
        text = f.read()
    assert old in text, (old, text[:400])
    with open(p, "w") as f:
        f.write(text.replace(old, new, 1))


IMPORT = "name: imp\ninput: {dir: ex}\noutput: {plots: false}\n"


def with_export(edit):
    """A setup that copies the prepared export to ex/ and applies edit(d)."""
    def setup(d):
        shutil.copytree(EXPORT, os.path.join(d, "ex"))
        edit(d)
    return setup


# --- the families ------------------------------------------------------------------

def yaml_structure():
    bomb = "name: d\na0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"a{i}: &a{i} [" + ", ".join(f"*a{i-1}" for _ in range(10)) + "]\n" for i in range(1, 9))
    files = {
        "alias_cycle": ("name: d\nx: &x [*x]\n", "an alias refers to a list or mapping that contains it"),
        "alias_cycle_map": ("name: d\nx: &x {y: *x}\n", "an alias refers to a list or mapping that contains it"),
        "billion_laughs": (bomb, "more than 1000000 lists and mappings"),
        # In an experiment that is otherwise valid: the aliases are unknown keys.
        "bomb_beside_a_valid_file": (TINY + bomb.split("\n", 1)[1], "more than 1000000 lists and mappings"),
        "duplicate_top_key": (TINY + "seed: 6\n", "seed: given twice, on lines 2 and 7"),
        "duplicate_nested_key": (TINY.replace("lambda_t: 128", "lambda_t: 128, lambda_t: 64"),
                                 "solver.lambda_t: given twice"),
        "second_document": (TINY + "---\nname: other\n", "2 YAML documents"),
        "key_is_a_list": (TINY + "? [a, b]\n: 1\n", "a key must be a plain name, got a list"),
        "not_a_mapping": ("- 1\n- 2\n", "expected a mapping at the top level"),
        "empty_file": ("", "expected a mapping at the top level"),
        "syntax_error": ("name: [unclosed\n", "not valid YAML"),
        "binary": (bytes(range(256)) * 4, "e.yaml: "),
        "empty_sweep_key": (TINY + "sweep: {'': [1, 2]}\n", "expected a key path"),
        "empty_zip_key": (TINY + "sweep: {zip: {'': [1, 2]}}\n", "expected a key path"),
        "empty_path_part": (TINY + "sweep: {noise..x: [1]}\n", "expected a key path"),
        "swept_twice_zip": (SWEPT + "  zip: {noise.fknee_hz: [0.1, 0.2]}\n", "swept twice"),
        "swept_in_section_too": (TINY + "sweep:\n  noise: [{fknee_hz: 0.5}]\n  noise.fknee_hz: [0.1]\n",
                                 "also set by the swept section sweep.noise"),
        "sweep_wraps": (TINY + "sweep:\n" + "".join(f"  scan.k{i}: [1, 2]\n" for i in range(64)),
                        "more than 100000 in one file"),
        "sweep_1e10": (TINY + "sweep:\n" + "".join(f"  noise.fknee_hz{i}: [{', '.join(['1'] * 100)}]\n"
                                                   for i in range(5)), "more than 100000 in one file"),
        "unknown_key": (TINY + "newsection: 1\n", "newsection: unknown key"),
        "huge_list_unknown_key": (TINY + "zz: [" + ", ".join(["1"] * 200000) + "]\n", "zz: unknown key"),
    }
    for name, (text, message) in files.items():
        yield Case("yaml/" + name, ["check", "e.yaml"], {2}, message, files={"e.yaml": text})
    yield Case("yaml/too_large", ["check", "big.yaml"], {2}, "more than the 16.0 MB",
               files={"big.yaml": TINY + "#" + "x" * 17_000_000 + "\n"})
    # --set values are YAML too.
    for name, value, message in [
            ("set_duplicate_key", "scan={nside: 32, nside: 16}", "--set scan={nside: 32, nside: 16}: scan.nside: given twice"),
            ("set_alias_cycle", "scan=&a [*a]", "an alias refers to a list or mapping that contains it"),
            ("set_bad_yaml", "scan.grid.lines=[1", "value is not valid YAML"),
            ("set_no_equals", "scan.grid", "--set expects key.path=value"),
            ("set_not_a_section", "seed.x=1", "'seed' is not a section")]:
        yield Case("yaml/" + name, ["check", "tiny.yaml", "--set", value], {2}, message)


def non_regular_inputs():
    def fifo(name):
        return lambda d: os.mkfifo(os.path.join(d, name))
    yield Case("input/experiment_fifo", ["check", "f.yaml"], {2}, "is a FIFO, not a regular file",
               files={}, setup=fifo("f.yaml"))
    yield Case("input/experiment_dir", ["check", "mine"], {2}, "is a directory, not an experiment file", files={})
    yield Case("input/experiment_missing", ["check", "nothere.yaml"], {2}, "no such file", files={})
    yield Case("input/experiment_device", ["check", "/dev/zero"], {2}, "is a character device", files={})
    yield Case("input/manifest_fifo", ["run", "imp.yaml", "--out", "out"], {2}, "is a FIFO",
               files={"imp.yaml": IMPORT},
               setup=with_export(lambda d: (os.remove(os.path.join(d, "ex", "manifest.yaml")),
                                            os.mkfifo(os.path.join(d, "ex", "manifest.yaml")))))
    yield Case("input/manifest_dir", ["run", "imp.yaml", "--out", "out"], {2}, "is a directory",
               files={"imp.yaml": IMPORT},
               setup=with_export(lambda d: (os.remove(os.path.join(d, "ex", "manifest.yaml")),
                                            os.mkdir(os.path.join(d, "ex", "manifest.yaml")))))
    yield Case("input/tod_fifo", ["run", "imp.yaml", "--out", "out"], {2}, "is a FIFO",
               files={"imp.yaml": IMPORT},
               setup=with_export(lambda d: (os.remove(os.path.join(d, "ex", "tod.npy")),
                                            os.mkfifo(os.path.join(d, "ex", "tod.npy")))))


def numbers():
    ints = ["scan.grid.lines", "scan.grid.passes", "scan.nside", "solver.lambda_t", "solver.max_iterations",
            "noise.realisations", "mpi.groups", "solver.rank"]
    bad_ints = [("2147483648", "must be an integer from"), ("-1", "must be"), ("1e400", ""),
                ("0x7fffffffffffffffff", "must be an integer from"), ("1.5", "integer"), ("abc", "integer")]
    for key in ints:
        for value, message in bad_ints:
            yield Case(f"number/{key}={value}", ["check", "tiny.yaml", "--set", f"{key}={value}"], {2},
                       key + ": " if not message else message)
    doubles = ["noise.fknee_hz", "noise.sigma2_k2", "noise.alpha", "sky.fwhm_arcmin", "solver.tolerance",
               "scan.sample_rate_hz"]
    for key in doubles:
        for value, message in [("1e400", "out of range of a double"), ("-1", "got -1"), (".nan", ""),
                               (".inf", ""), ("abc", "expected a number")]:
            yield Case(f"number/{key}={value}", ["check", "tiny.yaml", "--set", f"{key}={value}"], {2},
                       message or key)
    for value in ["18446744073709551615", str(2**64 - 2**40)]:
        yield Case(f"number/noise.realisation={value}", ["check", "tiny.yaml", "--set", f"noise.realisation={value}"],
                   {2}, "noise.realisation: must be at most")
    yield Case("number/noise.realisation=2^64", ["check", "tiny.yaml", "--set", f"noise.realisation={2**64}"], {2},
               "out of range")
    yield Case("number/realisation_is_fine", ["check", "tiny.yaml", "--set", f"noise.realisation={2**40}"], {0})
    yield Case("number/unsigned_minus_zero", ["check", "tiny.yaml", "--set", "noise.realisation=-0"], {0})
    # Sizes that imply more than any machine: refused by their size, not by a loop or an allocation.
    yield Case("size/grid_2^62", ["check", "tiny.yaml", "--set", "scan.grid.lines=2147483647", "--set",
                                  "scan.grid.passes=2147483647"], {2}, "samples")
    yield Case("size/sample_rate_1e12", ["check", "tiny.yaml", "--set", "scan.sample_rate_hz=1e12"], {2},
               "more than the 1e13 an experiment may have")
    yield Case("size/circle_speed_1e12", ["check", "circles.yaml", "--set", "scan.sample_rate_hz=1e12", "--set",
                                          "scan.scan_speed_deg_s=0.144"], {2},
               "samples per revolution", files={"circles.yaml": CIRCLES})
    yield Case("size/lambda_t_past_the_interval", ["check", "tiny.yaml", "--set", "solver.lambda_t=2147483647"], {0},
               stdout="valid, 1 run")
    yield Case("size/grid_4e10_check", ["check", "tiny.yaml", "--set", "scan.grid.lines=200000", "--set",
                                        "scan.grid.passes=100000"], {0, 1, 2}, None)


def sweeps_and_options():
    yield Case("option/out_twice", ["run", "tiny.yaml", "--out", "a", "--out", "b"], {2}, "--out given twice")
    yield Case("option/out_empty", ["run", "tiny.yaml", "--out", ""], {2}, "--out needs a folder")
    yield Case("option/out_is_a_file", ["run", "tiny.yaml", "--out", "mine/precious.txt"], {2}, "a file, not a folder")
    yield Case("option/out_through_a_file", ["run", "tiny.yaml", "--out", "mine/precious.txt/x"], {2},
               "is a file, not a folder")
    for opt in ["--resume", "--strict", "--retry-failed"]:
        yield Case(f"option/export{opt}", ["export", "tiny.yaml", "--out", "out", opt], {2},
                   f"export does not take {opt}")
    yield Case("option/export--reuse", ["export", "tiny.yaml", "--out", "out", "--reuse", "mine"], {2},
               "export does not take --reuse")
    yield Case("option/check--out", ["check", "tiny.yaml", "--out", "out"], {2}, "check does not take --out")
    yield Case("option/unknown", ["run", "tiny.yaml", "--frobnicate"], {2}, "unknown option --frobnicate")
    for value in ["-1", "abc", "0", "nan"]:
        yield Case(f"option/memory_limit={value}", ["check", "tiny.yaml", "--memory-limit", value], {2},
                   "--memory-limit")
    yield Case("option/memory_limit_twice", ["check", "tiny.yaml", "--memory-limit", "2", "--memory-limit=3"], {2},
               "--memory-limit given twice")
    yield Case("option/reuse_not_a_result", ["run", "tiny.yaml", "--out", "out", "--reuse", "mine"], {2},
               "not a result folder")
    yield Case("option/two_files", ["check", "tiny.yaml", "tiny.yaml"], {2}, "unexpected argument")
    yield Case("option/fit_noise_out_twice", ["fit-noise", "mine", "--out", "a.tsv", "--out", "b.tsv"], {2},
               "--out given twice")
    yield Case("option/wisdom_folder_missing", ["check", "tiny.yaml", "--set", "solver.fft_wisdom=nodir/w"], {2},
               "its folder nodir does not exist")
    yield Case("option/wisdom_is_a_dir", ["run", "tiny.yaml", "--out", "out", "--set", "solver.fft_wisdom=mine"],
               {4}, "is not a regular file")


def result_folders():
    def lock_link(d):
        os.makedirs(os.path.join(d, "out"))
        os.symlink(os.path.join(d, "mine", "precious.txt"), os.path.join(d, "out", ".lock"))
    def lock_fifo(d):
        os.makedirs(os.path.join(d, "out"))
        os.mkfifo(os.path.join(d, "out", ".lock"))
    for command in ["run", "export"]:
        yield Case(f"folder/{command}_lock_is_a_symlink", [command, "tiny.yaml", "--out", "out"], {1},
                   "symbolic link", setup=lock_link)
        yield Case(f"folder/{command}_lock_is_a_fifo", [command, "tiny.yaml", "--out", "out"], {1},
                   "not a plain file", setup=lock_fifo)
    def linked(name, target):
        def setup(d):
            os.makedirs(os.path.join(d, "out"))
            os.symlink(os.path.join(d, "mine", target), os.path.join(d, "out", name))
        return setup
    # Outputs through a symbolic link the user left in --out: the journal
    # folder is refused; the tables are replaced (renamed over), not followed.
    yield Case("folder/journal_is_a_symlink", ["run", "tiny.yaml", "--out", "out"], {1},
               "out/journal is a symbolic link", setup=linked("journal", "notes"))
    yield Case("folder/runs_tsv_is_a_symlink", ["run", "tiny.yaml", "--out", "out"], {0},
               setup=linked("runs.tsv", "precious.txt"))
    def reexport(d):
        subprocess.run([MAPMAKER, "export", "tiny.yaml", "--out", "out"], cwd=d, capture_output=True, check=True)
        with open(os.path.join(d, "out", "my_backup.npy"), "w") as f:
            f.write("mine\n")
        os.makedirs(os.path.join(d, "out", "run7"))
        with open(os.path.join(d, "out", "run7", "README"), "w") as f:
            f.write("mine\n")
    yield Case("folder/reexport_keeps_user_files", ["export", "tiny.yaml", "--out", "out"], {0}, setup=reexport,
               stdout="wrote: out/manifest.yaml")


def exports():
    yield Case("export/plain_import_solves", ["run", "imp.yaml", "--out", "out"], {0}, files={"imp.yaml": IMPORT},
               setup=with_export(lambda d: None))
    npy = {
        "shape_overflow": (lambda d: replace_header(os.path.join(d, "ex", "tod.npy"),
                                                    npy_header("<f8", [2**61 + 1]))
                           or edit_manifest(d, "tod: {file: tod.npy, dtype: <f8, shape: [48000]}",
                                            "tod: {file: tod.npy, dtype: <f8, shape: [%d]}" % (2**61 + 1)),
                           "needs more than 2^64 bytes"),
        "shape_digits_overflow": (lambda d: replace_header(os.path.join(d, "ex", "tod.npy"),
                                                           npy_header("<f8", [10**30])), "beyond 2^64"),
        "header_4gib": (lambda d: open(os.path.join(d, "ex", "tod.npy"), "wb").write(
            b"\x93NUMPY\x02\x00" + struct.pack("<I", 0xFFFFFFF0) + b"{"), "header length"),
        "truncated": (lambda d: os.truncate(os.path.join(d, "ex", "tod.npy"), 1000), "holds 1000 bytes"),
        "big_endian": (lambda d: replace_header(os.path.join(d, "ex", "tod.npy"), npy_header(">f8", [48000])),
                       "big-endian"),
        "not_npy": (lambda d: open(os.path.join(d, "ex", "tod.npy"), "w").write("hello\n"), "not a .npy file"),
        "manifest_duplicate_key": (lambda d: edit_manifest(d, "nside: 32\n", "nside: 32\nnside: 16\n"),
                                   "nside: given twice"),
        "manifest_second_document": (lambda d: open(os.path.join(d, "ex", "manifest.yaml"), "a").write(
            "---\nformat: other\n"), "2 YAML documents"),
        "manifest_alias_cycle": (lambda d: open(os.path.join(d, "ex", "manifest.yaml"), "a").write(
            "extra: &x [*x]\n"), "an alias refers to"),
        "manifest_shape_mismatch": (lambda d: edit_manifest(d, "shape: [48000]}", "shape: [47999]}"),
                                    "manifest says [47999]"),
    }
    for name, (edit, message) in npy.items():
        yield Case("export/" + name, ["run", "imp.yaml", "--out", "out"], {2}, message, files={"imp.yaml": IMPORT},
                   setup=with_export(edit))
    data = {
        "tod_nan": (lambda d: set_f8(os.path.join(d, "ex", "tod.npy"), 100, float("nan")), "tod is nan at sample 100"),
        "tod_1e308": (lambda d: set_f8(os.path.join(d, "ex", "tod.npy"), 7, 1e308), "sample 7"),
        "pixel_outside": (lambda d: set_i8(os.path.join(d, "ex", "pixels.npy"), 42, 10**9), "outside the map"),
        "weight_inf": (lambda d: set_f8(os.path.join(d, "ex", "weights.npy"), 3 * 5 + 2, float("inf")),
                       "pointing weight U (sin 2ψ) is inf at sample 5"),
        "ninv_nan": (lambda d: set_f8(os.path.join(d, "ex", "ninv_rows.npy"), 7, float("nan")), "lag 7 is nan"),
    }
    for name, (edit, message) in data.items():
        yield Case("export/" + name, ["run", "imp.yaml", "--out", "out"], {4}, message, files={"imp.yaml": IMPORT},
                   setup=with_export(edit))


def tables_and_limits():
    tables = {"comments": ("# L TT EE BB TE\n# none\n", "table stops at L = 0"),
              "binary": (bytes(range(1, 256)) * 8, "expected 5 columns"),
              "negative": ("2 -1 1 1 0\n3 1 1 1 0\n", "must be finite and >= 0"),
              "empty": ("", "empty file")}
    for name, (text, message) in tables.items():
        for command in ["check", "run"]:
            yield Case(f"table/cl_{name}_{command}", [command, "tiny.yaml", "--set", "sky.cl_file=cl.dat"] +
                       (["--out", "out"] if command == "run" else []), {2}, message,
                       files={"tiny.yaml": TINY, "cl.dat": text})
    yield Case("table/lmax_past_the_table", ["check", "tiny.yaml", "--set", "sky.lmax=7000"], {2},
               "sky.lmax: beyond the C_ℓ table")
    # An 8 MiB ulimit -f (MPI starts above about 4.5): a 75 MB map, an 11.5 MB
    # weights.npy. The library's error stacks are held back: one line.
    yield Case("limit/fsize_run_map", ["run", "tiny.yaml", "--out", "out", "--set", "output.maps=true", "--set",
                                       "scan.nside=512", "--set", "sky.nside=512"], {1},
               "cannot write the FITS map: File too large", fsize_kib=8 * 1024)
    yield Case("limit/fsize_export", ["export", "tiny.yaml", "--out", "out", "--set", "scan.grid.lines=240"], {1},
               "out/weights.npy: cannot write: File too large", fsize_kib=8 * 1024)
    # Below that Open MPI's own start fails, with its own text: the warning
    # before it names the limit. (Under AddressSanitizer PMIx's failing
    # start asks malloc for 2⁶⁴ − 29 bytes, in libpmix, and ASan aborts.)
    yield Case("limit/fsize_below_mpi", ["check", "tiny.yaml"], {1}, "the file size limit (ulimit -f) is 2048 KiB",
               fsize_kib=2 * 1024, one_line=False, sanitized=False)
    yield Case("limit/memory_refused", ["run", "tiny.yaml", "--out", "out", "--memory-limit", "0.001"], {1},
               "memory")
    yield Case("limit/sigma2_underflow", ["run", "tiny.yaml", "--out", "out", "--set", "noise.sigma2_k2=1e-300"], {4},
               "noise.sigma2_k2")
    yield Case("limit/beam_1e6", ["run", "tiny.yaml", "--out", "out", "--set", "sky.fwhm_arcmin=1e6"], {4},
               "sky.fwhm_arcmin")


def under_mpirun():
    """The same refusals on several processes: one message, no MPI_ABORT banner."""
    yield Case("mpi/bad_yaml", ["check", "e.yaml"], {2}, "2 YAML documents", files={"e.yaml": TINY + "---\n"}, ranks=2)
    yield Case("mpi/out_is_a_file", ["run", "tiny.yaml", "--out", "mine/precious.txt"], {2}, "a file, not a folder",
               ranks=3)
    yield Case("mpi/export", ["export", "tiny.yaml", "--out", "out"], {2}, "export runs on one process", ranks=2)
    yield Case("mpi/bad_data", ["run", "imp.yaml", "--out", "out"], {4}, "tod is nan at sample 100",
               files={"imp.yaml": IMPORT},
               setup=with_export(lambda d: set_f8(os.path.join(d, "ex", "tod.npy"), 100, float("nan"))), ranks=2)
    # Met by the process holding the grid's one interval only.
    yield Case("mpi/noise_row_on_one_process", ["run", "tiny.yaml", "--out", "out", "--set", "noise.sigma2_k2=1e-300"],
               {4}, "noise.sigma2_k2", ranks=2)
    yield Case("mpi/lock_is_a_symlink", ["run", "tiny.yaml", "--out", "out"], {1}, "symbolic link", ranks=2,
               setup=lambda d: (os.makedirs(os.path.join(d, "out")),
                                os.symlink(os.path.join(d, "mine", "precious.txt"), os.path.join(d, "out", ".lock"))))


def all_cases():
    for family in (yaml_structure, non_regular_inputs, numbers, sweeps_and_options, result_folders, exports,
                   tables_and_limits, under_mpirun):
        yield from family()


# --- running one case ----------------------------------------------------------------

def preexec(fsize_kib):
    def f():
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)  # as a shell would leave it
        if fsize_kib:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize_kib * 1024, fsize_kib * 1024))
    return f


def error_lines(stderr):
    return [l for l in stderr.splitlines() if l.startswith("mapmaker: ") and not l.startswith("mapmaker: warning:")]


def run_case(case, scratch):
    d = tempfile.mkdtemp(prefix="case_", dir=scratch)
    user_files(d)
    for name, text in case.files.items():
        with open(os.path.join(d, name), "wb" if isinstance(text, bytes) else "w") as f:
            f.write(text)
    if case.setup:
        case.setup(d)
    out = "out"
    if "--out" in case.args:
        out = case.args[case.args.index("--out") + 1].split("/")[0] or "out"
    skip = {out, "a", "b"} if out not in ("mine",) else set()
    before = snapshot(d, skip)
    env = dict(os.environ, OMP_NUM_THREADS="1", **case.env)
    command = [MAPMAKER] + case.args
    if case.ranks > 1:
        # Open MPI refuses root unless told, and more processes than cores unless oversubscribed.
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        command = ["mpirun", "--oversubscribe", "-np", str(case.ranks)] + command
    start = time.monotonic()
    try:
        p = subprocess.run(command, cwd=d, capture_output=True, text=True, errors="replace",
                           timeout=3 * LIMIT_S, env=env, preexec_fn=preexec(case.fsize_kib))
        status, stdout, stderr = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        status, stdout, stderr = "hung", str(e.stdout or ""), str(e.stderr or "")
    took = time.monotonic() - start
    problems = []
    if status == "hung" or took > LIMIT_S:
        problems.append(f"took {took:.1f} s (limit {LIMIT_S:.0f} s)")
    elif status < 0:
        problems.append(f"killed by signal {-status} ({signal.Signals(-status).name})")
    elif status not in case.status:
        problems.append(f"exit {status}, want {sorted(case.status)}")
    if status != "hung" and status != 0:
        lines = error_lines(stderr)
        if not lines and case.one_line:
            problems.append("no 'mapmaker: …' line on stderr")
        elif status in (1, 2) and case.one_line and len(lines) != 1:
            problems.append(f"{len(lines)} 'mapmaker:' lines, want one")
        if case.message and case.message not in stderr:
            problems.append(f"stderr lacks {case.message!r}")
        for bad in ("what():", "terminate called", "basic_filebuf", "std::bad_alloc", "vector::", "MPI_ABORT",
                    "Segmentation", "fitshandle", "Error writing data buffer", "AddressSanitizer",
                    "runtime error:", "LeakSanitizer"):
            if bad in stderr:
                problems.append(f"stderr has {bad!r}")
        if "FITS error" in stderr.splitlines():  # HEALPix's own line, not the suite's message naming it
            problems.append("stderr has HEALPix's 'FITS error' line")
    if case.stdout and case.stdout not in stdout:
        problems.append(f"stdout lacks {case.stdout!r}")
    after = snapshot(d, skip)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    if changed:
        problems.append("changed outside --out: " + ", ".join(changed[:5]))
    if problems:
        tail = "\n".join("      " + l for l in (stderr.strip().splitlines()[-4:]))
        return f"FAIL {case.name}: " + "; ".join(problems) + ("\n" + tail if tail else "")
    shutil.rmtree(d, ignore_errors=True)
    return None


def make_export(scratch):
    d = os.path.join(scratch, "export_src")
    os.makedirs(d)
    with open(os.path.join(d, "tiny.yaml"), "w") as f:
        f.write(TINY)
    subprocess.run([MAPMAKER, "export", "tiny.yaml", "--out", "ex"], cwd=d, capture_output=True, check=True)
    return os.path.join(d, "ex")


def main():
    global EXPORT
    scratch = tempfile.mkdtemp(prefix="mapmaker_hostile_")
    try:
        EXPORT = make_export(scratch)
        sanitized = os.environ.get("MAPMAKER_SANITIZED") == "1"
        cases = [c for c in all_cases() if FILTER in c.name and (c.sanitized or not sanitized)]
        names = [c.name for c in cases]
        assert len(names) == len(set(names)), "two cases share a name"
        failures = []
        start = time.monotonic()
        for c in cases:
            f = run_case(c, scratch)
            if f:
                failures.append(f)
                print(f, flush=True)
        print(f"{len(cases) - len(failures)} of {len(cases)} hostile cases passed in "
              f"{time.monotonic() - start:.0f} s")
        return 1 if failures else 0
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
