#!/usr/bin/env python3
"""tests/fuzz/fuzz.py - a grammar-based fuzzer of dymoflaps command scripts.

    tests/fuzz/fuzz.py BIN [-n N] [--seed S] [--only I] [--failures DIR]
                       [--timeout SEC] [--jobs J] [--print]

The grammar comes from the program itself: the commands and their usage
lines (`--man-table commands`), the parameters with their scopes, ranges,
units and choices (`help parameters`), the variables (`help variables`),
the steppers and aero models (`--man-table steppers|aero`).  Each script is
a preamble (a shipped vehicle, or a new one, with a small dt and tend) and
a few lines: expansions of a command's usage line with random values and
units, mutated lines of the shipped scripts (data/, scripts/), random
bytes.  It runs under `timeout` through a script file, `-c`, standard
input or typed at the prompt on a pseudo-terminal (Tab completion), with
the sanitizers' reports fatal (exit 86 for ASan/LSan, 87 for UBSan), in a
temporary directory of its own with `--db :memory:` or a temporary
database.

A failure is a sanitizer report, a hang (no exit within --timeout), or an
exit status other than 0 and 1 (or 2, an option error, in the few runs
whose command-line options are fuzzed too; or 128 + the signal in the few
sent SIGINT, SIGTERM or SIGHUP at a random moment).  Each failing script is kept in
DIR/SEED-I/ (script.dmf, how it was run, its stderr); script I of seed S is
made again, alone, by `--seed S --only I` (`--print` writes it out).
Ends with one line "fuzz: N executions, K failures (sanitizer reports: A,
hangs: B)"; exits 1 when K > 0.
"""
import argparse
import concurrent.futures
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import select
import tempfile
import threading
import tty
import time

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ASAN_RC, UBSAN_RC = 86, 87
ASAN_OPTIONS = "exitcode=%d:abort_on_error=0:detect_leaks=1:halt_on_error=1" % ASAN_RC
UBSAN_OPTIONS = "exitcode=%d:halt_on_error=1:print_stacktrace=1" % UBSAN_RC
TIMEOUT = shutil.which("timeout") or "timeout"
SAN_MARK = re.compile(r"ERROR: (Address|Leak)Sanitizer|runtime error:|"
                      r"ERROR: UndefinedBehaviorSanitizer|SUMMARY: (Address|Undefined|Leak)")


# ---------------------------------------------------------------- the tables

def query(binary, *args):
    r = subprocess.run([binary, "--db", ":memory:", "-q"] + list(args),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       stdin=subprocess.DEVNULL, timeout=30)
    return r.stdout.decode("utf-8", "replace")


class Param:
    def __init__(self, name, scope, text):
        self.name, self.scope, self.text = name, scope, text
        self.choices = None
        self.lo = self.hi = None
        self.unit = ""
        self.integer = "(an integer)" in text
        self.auto = "auto" in text
        self.is_text = "text of at most" in text
        m = re.search(r"one of: (.*)$", text)
        if m:
            self.choices = m.group(1).split()
        m = re.search(r"(-?[0-9.e+]+) <=? value <=? (-?[0-9.e+]+)\s*(.*)$", text)
        if m:
            self.lo, self.hi = float(m.group(1)), float(m.group(2))
            self.unit = m.group(3).replace("(an integer)", "").strip()


class Tables:
    def __init__(self, binary):
        self.commands = {}                      # name -> usage
        for line in query(binary, "--man-table", "commands").splitlines():
            if line.startswith(".B "):
                usage = line[3:].replace("\\-", "-")
                self.commands[usage.split()[0]] = usage
        self.params = []
        for line in query(binary, "-c", "help parameters").splitlines():
            m = re.match(r"\s+(\S+)\s+(vehicle|case|session)\s+(.*)$", line)
            if m:
                self.params.append(Param(*m.groups()))
        self.pnames = [p.name for p in self.params]
        self.vars = []
        for line in query(binary, "-c", "help variables").splitlines():
            f = line.split()
            if f and line.startswith("  "):
                self.vars.append(f[0])
        self.steppers = self.man_names(binary, "steppers")
        self.aeros = self.man_names(binary, "aero")
        self.modes = ["short-period", "phugoid", "dutch-roll", "roll-subsidence",
                      "spiral", "heave", "nosuchmode"]
        self.units = sorted({p.unit for p in self.params if p.unit} |
                            {"rad", "deg", "rad/s", "rpm", "kt", "ft", "ft/min", "nmi",
                             "mph", "lb", "slug", "lbf", "slug ft^2", "g", "s", "ms",
                             "min", "h", "km/h", "furlong", "K", "%", "1/rad"})
        if not self.commands or not self.params or not self.vars:
            sys.exit("fuzz: cannot read the tables of %s" % binary)

    @staticmethod
    def man_names(binary, what):
        return [l[3:].split()[0] for l in query(binary, "--man-table", what).splitlines()
                if l.startswith(".B ")]


def shipped_lines():
    """The command lines of the shipped scripts, without those that would
    make a long flight (run, step, dt, tend, sources of other scripts)."""
    out = []
    for d in ("data", "scripts", "scripts/thesis", "scripts/validation"):
        p = os.path.join(TOP, d)
        if not os.path.isdir(p):
            continue
        for f in sorted(os.listdir(p)):
            if not f.endswith(".dmf"):
                continue
            with open(os.path.join(p, f), encoding="utf-8", errors="replace") as fh:
                for line in fh:
                    line = line.rstrip("\n")
                    w = line.split()
                    if not w or w[0].startswith("#"):
                        continue
                    if w[0] in ("run", "step", "rerun", "source", "excite", "compare"):
                        continue
                    if w[0] == "set" and len(w) > 1 and w[1] in (
                            "dt", "tend", "uvlm.nc", "uvlm.rows", "wing.nx", "wing.ny",
                            "store.every", "store.dt", "flap.f", "plot.gnuplot"):
                        continue
                    out.append(line)
    return out


# ---------------------------------------------------------------- the grammar

def parse_usage(usage):
    """A usage line as a tree: ('alt', [seq...]), ('seq', [item...]),
    ('opt', tree), ('word', w)."""
    usage = usage.replace("Y[,Y...]", "YLIST").replace("M[,M...]", "MLIST")
    toks = re.findall(r"\[|\]|\||[^\s\[\]|]+", usage)
    pos = [0]

    def alt():
        seqs = [seq()]
        while pos[0] < len(toks) and toks[pos[0]] == "|":
            pos[0] += 1
            seqs.append(seq())
        return ("alt", seqs)

    def seq():
        items = []
        while pos[0] < len(toks) and toks[pos[0]] not in ("|", "]"):
            t = toks[pos[0]]
            pos[0] += 1
            if t == "[":
                items.append(("opt", alt()))
                if pos[0] < len(toks) and toks[pos[0]] == "]":
                    pos[0] += 1
            else:
                items.append(("word", t))
        return ("seq", items)

    return alt()


class Gen:
    def __init__(self, tables, rng, mutable):
        self.t, self.r, self.mutable = tables, rng, mutable
        self.trees = {}
        for c, u in tables.commands.items():
            tree = parse_usage(u)           # "db open FILE | close": each with its "db"
            for sq in tree[1]:
                if not sq[1] or sq[1][0] != ("word", c):
                    sq[1].insert(0, ("word", c))
            self.trees[c] = tree
        self.names = ["a", "b", "jetstar", "drone", "drone-glide", "x" * 300, "é", "-", "1"]
        self.dt, self.tend = 0.01, 0.05
        self.vocab = (list(tables.commands) + tables.pnames + tables.vars + tables.steppers
                      + tables.aeros + tables.modes + tables.units
                      + ["on", "off", "auto", "last", "vs", "to", "run", "every", "continue",
                         "long", "lat", "full", "linear", "traj", "runs", "live", ";", "#",
                         "\\", "'", '"', "0", "-1", "1e308", "nan", "inf", "*", "?"])

    # values ------------------------------------------------------------
    def number(self, lo=None, hi=None, integer=False):
        r = self.r
        k = r.random()
        if lo is not None and k < 0.55:
            lo2, hi2 = lo, hi
            if hi2 - lo2 > 1e4:           # mostly modest magnitudes
                lo2, hi2 = max(lo2, -1e3), min(hi2, 1e3)
            v = r.uniform(lo2, hi2)
            return str(int(round(v))) if integer else repr(round(v, r.randint(0, 8)))
        if lo is not None and k < 0.75:
            return r.choice([repr(lo), repr(hi), repr(-lo), repr(hi * 1.0000001),
                             repr(lo - 1), repr(hi + 1), "%g" % lo, "%.17g" % hi])
        return r.choice(["0", "-0", "1", "-1", "0.5", "1e-300", "1e308", "1e309", "-1e309",
                         "nan", "NaN", "inf", "-inf", "0x10", "1,5", "1.5.5", "", "1e",
                         "+", "-", ".", "1e-5", "2147483648", "-2147483649",
                         "9223372036854775808", "4294967296", "1" * 400, "3.", ".5",
                         "1_000", "12abc", "auto"])

    def unit(self, p=None):
        r = self.r
        k = r.random()
        if p is not None and p.unit and k < 0.5:
            return p.unit
        if k < 0.85:
            return r.choice(self.t.units)
        return r.choice(["", "m m m", "kg^-1", "m/s^2 s", "1/0", "m^999", "(", "ft^2)",
                         "deg deg", "%%", "m^0.5", "celsius", "kelvin", "1e3 m"])

    def set_value(self, p):
        r = self.r
        if p.name == "plot.gnuplot":            # never a program other than gnuplot
            return r.choice(["gnuplot", "/nonexistent/gnuplot", "x" * 256, "x" * 255, ""])
        if p.name in ("dt", "tend"):
            if p.name == "dt":
                v = r.choice([0.001, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1, 10, 0, -1, 11])
            else:
                v = r.choice([0, 0.001, 0.01, 0.05, 0.1, 0.3, -1, 1e9])
            dt = v if p.name == "dt" else self.dt
            tend = v if p.name == "tend" else self.tend
            if 0 < dt <= 10 and 0 <= tend <= 1e8:
                if tend / dt > 2000:
                    return self.set_value(p)
                self.dt, self.tend = dt, tend
            return repr(v)
        if p.name in ("wing.nx", "wing.ny", "uvlm.rows"):
            return str(r.choice([0, 1, 2, 3, 4, 8, -1, 65, 401, 100001]))
        if p.name == "uvlm.nc":
            return r.choice(["0", "0.5", "1", "2", "1001", "-1"])
        if p.name == "store.every":
            return r.choice(["0", "1", "2", "7", "1000000000", "-1", "1000000001"])
        if p.name == "flap.f":
            return r.choice(["0", "0.5", "1", "5", "20", "1001", "-1"])
        if p.choices and r.random() < 0.8:
            return r.choice(p.choices)
        if p.auto and r.random() < 0.2:
            return "auto"
        if p.is_text:
            return r.choice(["x", "a b", "", "\t"])
        return self.number(p.lo, p.hi, p.integer)

    def steps_ok(self, seconds):
        return seconds / self.dt <= 2000

    def placeholder(self, w):
        r, t = self.r, self.t
        base = w.strip(".,")
        if w in ("YLIST", "MLIST"):
            n = r.randint(1, 3)
            items = [r.choice(t.vars + ["z + 9.81/2*t**2", "final_z", "sin(t)", "1/0",
                                        "final_" + r.choice(t.vars), "nosuch"])
                     for _ in range(n)]
            return ",".join(items).replace(" ", "") if r.random() < 0.7 else ",".join(items)
        if base in ("NAME", "FROM"):
            return r.choice(self.names)
        if base == "VALUE":
            return self.number()
        if base == "UNIT":
            return self.unit()
        if base == "TIME":
            v = r.choice([0, 0.001, 0.01, 0.02, 0.05, 0.1, -1, 1e308])
            return repr(v) if v <= 0 or v > 1e100 or self.steps_ok(v) else "0.01"
        if base == "ID" and r.random() < 0.7:
            return str(r.randint(1, 3))
        if base in ("N", "AMPLITUDE", "ID"):
            return self.number(0, 50, base != "AMPLITUDE")
        if base in ("VAR", "X", "Y"):
            return r.choice(t.vars + ["nosuch", "t*2", "final_t"])
        if base == "MODE":
            return r.choice(t.modes)
        if base == "PARAM":
            return r.choice(t.pnames + ["nosuch"])
        if base.startswith("FILE") or base == "FILE.csv":
            ext = w[4:] if w.startswith("FILE.") else r.choice(
                [".txt", ".png", ".svg", ".pdf", ".csv", ".gp", ".dmf", ".db", ""])
            return r.choice(["out", "sub/dir/out", "self", "jetstar", "drone", "",
                             "'with space'", "/nonexistent/x", "."]) + ext
        if base == "COMMAND":
            return r.choice(list(t.commands) + ["parameters", "variables", "steppers",
                                                "aero", "frames", "nosuch"])
        if base == "PATTERN":
            return r.choice(["store.*", "flap.*", "*", "?", "[", "init.[xyz]", "C*",
                             "\\*", "[!a-z]*"])
        if base == "TEXT":
            return self.random_text()
        if base == "...":
            return ""
        return w

    def expand(self, tree, out, depth=0):
        r = self.r
        kind = tree[0]
        if kind == "alt":
            self.expand(r.choice(tree[1]), out, depth)
        elif kind == "seq":
            for it in tree[1]:
                self.expand(it, out, depth)
        elif kind == "opt":
            if r.random() < 0.5:
                self.expand(tree[1], out, depth)
        else:
            w = tree[1]
            if w == "...":                  # "plot traj ...": the rest as for plot
                out.append(r.choice(["", "run 1", "last 2", "to out.png", "vs x", "t"]))
            elif w.endswith("..."):
                for _ in range(r.randint(1, 3)):
                    out.append(self.placeholder(w[:-3]))
            elif w.isupper() or w.startswith("FILE"):
                out.append(self.placeholder(w))
            elif "|" in w:
                out.append(r.choice(w.split("|")))
            else:
                out.append(w)

    def command_line(self):
        r, t = self.r, self.t
        cmd = r.choice(list(t.commands) + ["set"] * 6 + ["run", "step", "print", "show"])
        if cmd == "set":
            p = r.choice(t.params)
            words = ["set", p.name, self.set_value(p)]
            if r.random() < 0.35:
                words.append(self.unit(p))
            return " ".join(words)
        out = []
        self.expand(self.trees[cmd], out)
        line = " ".join(w for w in out if w != "")
        if cmd == "sweep":  # never `submit` to a Slurm cluster the machine may belong to
            line = line.replace(" submit", "")
        if cmd == "source":
            line = "source " + r.choice(["jetstar.dmf", "drone.dmf", "self.dmf", "nosuch.dmf",
                                         "script.dmf", ".", "/", "data"])
        return line

    # mutations -------------------------------------------------------------
    def random_text(self):
        r = self.r
        n = r.randint(0, 40)
        alphabet = "abcxyz019 .,;#'\"\\\t-_*?[]{}()$%^&|<>~`\x01\x7f"
        s = "".join(r.choice(alphabet) for _ in range(n))
        if r.random() < 0.2:
            s += bytes(r.randint(0x80, 0xff) for _ in range(r.randint(1, 4))).decode("latin-1")
        return s

    def mutate(self, line):
        r = self.r
        w = line.split(" ")
        for _ in range(r.randint(1, 3)):
            k = r.randint(0, 6)
            i = r.randrange(len(w)) if w else 0
            if k == 0 and w:
                w[i] = r.choice(self.vocab)
            elif k == 1 and w:
                del w[i]
            elif k == 2:
                w.insert(i, r.choice(self.vocab))
            elif k == 3 and w:
                w.insert(i, w[i])
            elif k == 4 and w:
                s = w[i]
                if s:
                    j = r.randrange(len(s))
                    w[i] = s[:j] + r.choice("0123456789.-+e;#'\"\\ \x00") + s[j + 1:]
            elif k == 5:
                w.append(self.number())
            else:
                w = w[:r.randint(0, len(w))]
        return " ".join(w)

    def valid_line(self):
        """A line that is likely to work, so that a script gets past it."""
        r, t = self.r, self.t
        v = lambda: r.choice(t.vars)
        i = lambda: str(r.randint(1, 3))
        return r.choice([
            "run", "run", "run continue", "step", "step 3", "step continue 2", "reset",
            "run %r" % r.choice([0.01, 0.02]), "print " + " ".join(v() for _ in range(3)),
            "watch %s %s every %d" % (v(), v(), r.randint(1, 5)), "watch off",
            "show state", "show forces", "show coeffs", "show derivatives", "show all",
            "show " + r.choice(["store.*", "flap.*", "init.*", "*"]), "show vehicle",
            "show case", "show euler", "show quat", "show rotation", "modes",
            "modes " + r.choice(["long", "lat", "full"]), "excite " + r.choice(t.modes[:5]),
            "compare linear", "compare linear long to cmp.txt", "runs", "runs last 2",
            "run show " + i(), "rerun " + i(), "load run " + i(), "compare %s %s" % (i(), i()),
            "db info", "db export %s out.csv" % i(), "db delete run " + i(), "db vacuum",
            "save vehicle", "save case", "save vehicle sv", "load vehicle sv",
            "load case " + r.choice(["c", "jetstar-cruise", "drone-glide"]),
            "plot %s vs %s to p.%s" % (v(), v(), r.choice(["png", "svg", "txt"])),
            "plot %s,%s run %s to p.txt" % (v(), v(), i()), "plot traj to t.txt",
            "plot runs final_%s vs %s last 3 to r.txt" % (v(), r.choice(t.pnames)),
            "plot %s script p.gp" % v(), "plot live %s every 2" % v(), "plot live off",
            "replot", "vehicle list", "case list", "vehicle copy v v2", "case copy c c2",
            "vehicle use v", "case use c", "db open other.db", "db close",
            "set store.runs on", "set store.every 2", "set plot.term dumb",
            "set aero " + r.choice(t.aeros), "set stepper " + r.choice(t.steppers),
            "set motion " + r.choice(["free", "captive"]), "help " + r.choice(list(t.commands)),
        ])

    def line(self):
        """A line; after one that may make another case current (a new one,
        or a sourced vehicle's: dt 0.001 s, tend 10 to 200 s), the small dt
        and tend again, so that a timeout means a hang, not a long flight."""
        line = self.any_line()
        w = line.split()
        if w and (w[0] == "source" or w[0] == "case" and len(w) > 1 and w[1] in ("new", "copy", "use")
                  or w[0] == "load" and len(w) > 1 and w[1] == "case"):
            line += "\nset dt %r\nset tend %r" % (self.dt, self.tend)
        return line

    def any_line(self):
        k = self.r.random()
        if k < 0.35:
            return self.valid_line()
        k = self.r.random()
        if k < 0.82:
            return self.command_line()
        if k < 0.89:
            return self.mutate(self.command_line())
        if k < 0.97 and self.mutable:
            return self.mutate(self.r.choice(self.mutable))
        return self.random_text()

    def preamble(self):
        r = self.r
        k = r.random()
        lines = []
        if k < 0.35:
            lines.append("source " + r.choice(["jetstar.dmf", "drone.dmf"]))
        elif k < 0.8:
            lines += ["vehicle new v", "case new c"]
            if r.random() < 0.7:
                lines.append("set aero " + r.choice(self.t.aeros))
            if r.random() < 0.5:
                lines.append("set stepper " + r.choice(self.t.steppers))
        self.dt = r.choice([0.01, 0.02, 0.05])
        self.tend = r.choice([0.02, 0.05, 0.1])
        if k < 0.8:
            lines += ["set dt %r" % self.dt, "set tend %r" % self.tend]
        else:
            self.dt, self.tend = 1e-3, 1e-2     # no vehicle yet: set fails at once
        if r.random() < 0.5:
            lines.append("set store.runs " + r.choice(["on", "off"]))
        if r.random() < 0.5:
            lines.append("set plot.term " + r.choice(["dumb", "svg", "png", "auto"]))
        return lines

    def script(self):
        r = self.r
        lines = self.preamble()
        for _ in range(r.randint(1, 14)):
            lines.append(self.line())
        if r.random() < 0.1:
            i = r.randrange(len(lines) + 1)
            lines.insert(i, lines[i - 1] if i else "")
        return lines


# ---------------------------------------------------------------- running

def make_case(tables, mutable, seed, i):
    rng = random.Random("%s:%d" % (seed, i))
    g = Gen(tables, rng, mutable)
    lines = g.script()
    how = rng.choice(["file"] * 12 + ["-c"] * 4 + ["stdin"] * 2 + ["-i"] * 2 + ["pty"])
    if how == "pty":                            # the prompt: readline with completion
        lines = [l + rng.choice(["", "", "\t", "\t\t", " \t\t"]) if rng.random() < 0.3 else l
                 for l in lines]
        for _ in range(rng.randint(0, 3)):
            j = rng.randrange(len(lines))
            cut = rng.randint(0, len(lines[j]))
            lines.insert(j, lines[j][:cut] + "\t\t\x15")   # complete, then kill the line
    db = rng.choice([":memory:"] * 3 + ["tmp"])
    return lines, how, db


def run_case(binary, tables, mutable, seed, i, timeout, failures):
    lines, how, db = make_case(tables, mutable, seed, i)
    text = "\n".join(lines) + "\n"
    shape = random.Random("%s:%d:shape" % (seed, i)).random()
    if shape < 0.03:                            # CRLF line ends
        text = text.replace("\n", "\r\n")
    elif shape < 0.06:                          # no newline at the end
        text = text[:-1]
    elif shape < 0.08:                          # a very long line
        text += "echo " + "x" * random.Random(i).choice([4095, 4096, 65536, 1 << 20]) + "\n"
    elif shape < 0.10:                          # raw bytes
        rb = random.Random("%s:%d:bytes" % (seed, i))
        text += "".join(chr(rb.randrange(256)) for _ in range(rb.randint(1, 300)))
    d = tempfile.mkdtemp(prefix="dmf-fuzz-")
    try:
        with open(os.path.join(d, "script.dmf"), "w", encoding="latin-1") as f:
            f.write(text)
        with open(os.path.join(d, "self.dmf"), "w") as f:
            f.write("source self.dmf\n")
        os.mkdir(os.path.join(d, "bin"))
        gp = shutil.which("gnuplot")
        if gp:
            os.symlink(gp, os.path.join(d, "bin", "gnuplot"))
        args = [binary, "--db", ":memory:" if db == ":memory:" else "fuzz.db"]
        if i % 3:
            args.append("-q")
        allowed = (0, 1)
        ro = random.Random("%s:%d:argv" % (seed, i))
        if ro.random() < 0.04:                  # the options themselves
            for _ in range(ro.randint(1, 3)):
                args += ro.choice([["--db"], ["-c"], ["--bogus"], ["-q"], ["-i"], ["--version"],
                                   ["--help"], ["--man-table"], ["--man-table", "nosuch"],
                                   ["--man-table", "commands"], ["-"], [""], ["nosuch.dmf"],
                                   ["--db", "/nonexistent/dir/x.db"], ["--db", ""], ["-c", ""],
                                   ["-c", "echo x"], ["--db", "script.dmf"], ["-x"], ["--"]])
            allowed = (0, 1, 2)                 # 2: an unknown option or one without its argument
        stdin = subprocess.DEVNULL
        if how == "file":
            args.append("script.dmf")
        elif how == "-c":
            sep = ";" if rng_choice(seed, i) else "\n"
            args += ["-c", sep.join(lines).replace("\0", "")]   # argv has no NUL
        elif how == "-i":
            args.append("-i")
            stdin = open(os.path.join(d, "script.dmf"), "rb")
        else:
            stdin = open(os.path.join(d, "script.dmf"), "rb")
        env = {"PATH": os.path.join(d, "bin"), "HOME": d, "ASAN_OPTIONS": ASAN_OPTIONS,
               "UBSAN_OPTIONS": UBSAN_OPTIONS, "DYMOFLAPS_PLOT_TIMEOUT": "2",
               "LC_ALL": "C", "TERM": "dumb"}
        cmd = [TIMEOUT, "-k", "2", str(timeout)] + args
        try:
            if how == "pty":
                rc, err = run_pty(cmd, d, env, text, timeout)
            elif ro.random() < 0.04:            # a signal at a random moment
                sig = ro.choice([signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
                allowed += (128 + sig,)
                p = subprocess.Popen(cmd, cwd=d, env=env, stdin=stdin,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                t = threading.Timer(ro.uniform(0, 0.15), lambda: p.poll() is None and
                                    os.kill(p.pid, sig))    # timeout passes it on
                t.start()
                err = p.communicate(timeout=timeout + 10)[1]
                t.cancel()
                rc = p.returncode
                args.append("(then signal %d at a random moment)" % sig)
            else:
                p = subprocess.run(cmd, cwd=d, env=env, stdin=stdin, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.PIPE, timeout=timeout + 10)
                rc, err = p.returncode, p.stderr
        except subprocess.TimeoutExpired:
            rc, err = 124, b""
        finally:
            if stdin is not subprocess.DEVNULL:
                stdin.close()
        if rc < 0:                              # killed by a signal: as a shell says it
            rc = 128 - rc
        errs = err.decode("utf-8", "replace")
        kind = None
        if rc in (ASAN_RC, UBSAN_RC) or SAN_MARK.search(errs):
            kind = "sanitizer"
        elif rc in (124, 137):
            kind = "hang"
        elif rc not in allowed:
            kind = "exit %d" % rc
        if kind:
            keep = os.path.join(failures, "%s-%d" % (seed, i))
            os.makedirs(keep, exist_ok=True)
            shutil.copy(os.path.join(d, "script.dmf"), keep)
            with open(os.path.join(keep, "stderr.txt"), "wb") as f:
                f.write(err)
            with open(os.path.join(keep, "how.txt"), "w") as f:
                f.write("%s\nrun as: %s (%s)\nreproduce: tests/fuzz/fuzz.py %s --seed %s "
                        "--only %d\n" % (kind, " ".join(repr(a) for a in args), how,
                                         binary, seed, i))
        return i, kind, errs
    finally:
        shutil.rmtree(d, ignore_errors=True)


def run_pty(cmd, cwd, env, text, timeout):
    """Runs cmd with a terminal as standard input and output (the prompt),
    typing text (and end of input) at it; stderr apart."""
    master, slave = os.openpty()
    tty.setraw(slave)       # as readline has it: typed ahead, the line editing is its own
    env = dict(env, TERM="dumb", COLUMNS="80", LINES="24")
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdin=slave, stdout=slave,
                         stderr=subprocess.PIPE)
    os.close(slave)
    # Typed, a control character or meta key is a readline command (^R
    # searches, ^V quotes, ESC prefixes): kept to tab, newline and ^U.  The
    # end works however the line is left: n answers "Display all ...
    # possibilities?" and --More--, else ^U kills it.  (Not ^G: aborting the
    # question leaks readline 8.2's copy of the line, rl_complete_internal.)
    typed = "".join(c if c in "\t\n\x15" or " " <= c < "\x7f" else "?" for c in text)
    data = (typed + "n\x15\nquit\n\x04").encode("latin-1")
    err = []
    t = threading.Thread(target=lambda: err.append(p.stderr.read()))
    t.start()
    deadline = time.time() + timeout + 10
    while True:                                 # type and drain the echo and output
        r, w, _ = select.select([master], [master] if data else [], [], 0.2)
        try:
            if r:
                os.read(master, 65536)
            if w and data:
                n = os.write(master, data[:256])
                data = data[n:]
        except OSError:                         # the program has gone
            break
        if p.poll() is not None or time.time() > deadline:
            break
    try:
        rc = p.wait(timeout=max(1, deadline - time.time()))
    except subprocess.TimeoutExpired:
        p.kill()
        rc = p.wait()
        rc = 124
    t.join()
    os.close(master)
    return rc, err[0] if err else b""


def rng_choice(seed, i):
    return random.Random("%s:%d:sep" % (seed, i)).random() < 0.5


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("-n", type=int, default=100)
    ap.add_argument("--seed", default=os.environ.get("FUZZ_SEED", "1"))
    ap.add_argument("--only", type=int)
    ap.add_argument("--failures", default=os.path.join(TOP, "build-san", "fuzz-failures"))
    ap.add_argument("--timeout", type=float, default=10)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--print", action="store_true", help="print the scripts, run nothing")
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    tables = Tables(binary)
    mutable = shipped_lines()
    todo = [a.only] if a.only is not None else list(range(a.n))
    if a.print:
        for i in todo:
            lines, how, db = make_case(tables, mutable, a.seed, i)
            print("# script %d (%s, db %s)" % (i, how, db))
            print("\n".join(lines))
        return 0
    counts = {"sanitizer": 0, "hang": 0}
    fails = 0
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(run_case, binary, tables, mutable, a.seed, i, a.timeout, a.failures)
                for i in todo]
        for fu in concurrent.futures.as_completed(futs):
            i, kind, errs = fu.result()
            if kind:
                fails += 1
                if kind in counts:
                    counts[kind] += 1
                first = next((l for l in errs.splitlines() if SAN_MARK.search(l)),
                             errs.strip().splitlines()[-1] if errs.strip() else "")
                print("fuzz: script %d of seed %s: %s: %s" % (i, a.seed, kind, first[:200]),
                      flush=True)
    print("fuzz: %d executions, %d failures (sanitizer reports: %d, hangs: %d)%s"
          % (len(todo), fails, counts["sanitizer"], counts["hang"],
             "; kept in %s" % a.failures if fails else ""))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
