#!/usr/bin/python3
"""Generates docs/configuration.md, the reference of every scenario key, from the config structs.

    deploy/docs/config_reference.py [--bin-dir build/bin] [--out docs/configuration.md] [--check]

The keys and their defaults come from the programs themselves: each process prints its
effective configuration for the built-in defaults (`--check`), so a default in the reference
is the default the build runs with. The meaning of each key is the doc comment of the struct
member that `visitFields` binds to it (`v("key", member)`), read from the headers; the unit
follows murmur's key suffixes (`_s`, `_m`, `_mps`, ...). --check compares the generated text
with the file instead of writing it (exit 1 when they differ, or when a key has no doc
comment), so a stale or incomplete reference fails a test.
"""
import argparse
import os
import re
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SOURCE_DIRS = ["common", "robot_agent", "world_sim", "monitor", "deploy"]

# (program, extra arguments, root struct): the owner of a key is the first program that reads it.
PROCESSES = [
    ("robot_agent", ["--id", "1"], "RobotAgentConfig"),
    ("world_sim", [], "WorldSimConfig"),
    ("monitor", [], "MonitorConfig"),
    ("murmur_launch", [], "LaunchConfig"),
]

# Key suffix -> unit, longest first.
UNITS = [
    ("_bytes_per_s", "B/s"), ("_bits_per_s", "bit/s"), ("_per_s", "1/s"), ("_radps", "rad/s"), ("_mps2", "m/s^2"),
    ("_mps", "m/s"), ("_ms", "ms"), ("_s", "s"), ("_m3", "m^3"), ("_m", "m"), ("_rad", "rad"), ("_deg", "deg"),
    ("_bytes", "B"), ("_percent", "%"), ("_hz", "Hz"), ("_px", "px"), ("_nats", "nats"), ("_bits", "bits"),
    ("_cells", "cells"),
]

DECL = re.compile(r"^\s*(?:static\s+|inline\s+|mutable\s+)*(?P<type>[A-Za-z_][\w:]*(?:<[^;]*?>)?)\s+(?P<name>\w+)\s*"
                  r"(?:=[^;]*|\{[^;]*\})?;\s*(?:///<\s*(?P<trail>.*))?$")
HEAD = re.compile(r"\b(struct|class)\s+(\w+)\s*(?:final\s*)?(?::[^;{]*)?\{")
VISIT = re.compile(r"void\s+visitFields\s*\(\s*V\s*&\s*v\s*\)\s*(?:const\s*)?\{")
BIND = re.compile(r'v\(\s*"(\w+)"\s*,\s*([\w.]+)\s*\)|([\w.]+)\.visitFields\(\s*v\s*\)')
ENUM_NAMES = re.compile(r"enumNames\(\s*(\w+)\s*\)\s*\{\s*return\s*\{\{(.*?)\}\};", re.S)


def matching_brace(text, open_at):
    depth = 0
    for i in range(open_at, len(text)):
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
            if depth == 0:
                return i
    return len(text) - 1


class Struct:
    def __init__(self, qualified, path):
        self.qualified = qualified
        self.path = path
        self.members = {}   # member name -> (type, doc)
        self.bindings = []  # (key or None, member expression): None = flattened visitFields
        self.doc = ""


def parse_structs(text, path, outer, out):
    pos = 0
    while True:
        m = HEAD.search(text, pos)
        if not m:
            return
        open_at = m.end() - 1
        close_at = matching_brace(text, open_at)
        qualified = (outer + "::" if outer else "") + m.group(2)
        body = text[open_at + 1:close_at]
        struct = Struct(qualified, path)
        struct.doc = doc_before(text, m.start())
        parse_structs(body, path, qualified, out)
        own = blank_nested(body, functions=False)  # nested types blanked
        parse_members(blank_nested(body, functions=True), struct)
        v = VISIT.search(own)
        if v:
            vis = own[v.end():matching_brace(own, v.end() - 1)]
            for b in BIND.finditer(vis):
                struct.bindings.append((b.group(1), b.group(2)) if b.group(1) else (None, b.group(3)))
        out.setdefault(m.group(2), []).append(struct)
        if qualified != m.group(2):
            out.setdefault(qualified, []).append(struct)
        pos = close_at + 1


def doc_before(text, at):
    """The /// comment lines right above position `at` (a declaration's head), joined."""
    lines = text[:at].split("\n")[:-1]
    doc = []
    while lines and lines[-1].strip().startswith("///"):
        doc.insert(0, lines.pop().strip()[3:].strip())
    return " ".join(doc)


def blank_nested(body, functions):
    """The body with nested struct/class/enum bodies (and function bodies) blanked, lines kept."""
    out = list(body)
    pos = 0
    while True:
        i = body.find("{", pos)
        if i < 0:
            break
        j = matching_brace(body, i)
        line_start = body.rfind("\n", 0, i) + 1
        head = body[line_start:i]
        nested_type = re.search(r"\b(struct|class|enum)\b", head)
        function = re.search(r"\)\s*(const\s*)?(noexcept\s*)?(->.*)?$", head.strip())
        if nested_type or (functions and function):
            for k in range(i + 1, j):
                if out[k] != "\n":
                    out[k] = " "
        pos = j + 1
    return "".join(out)


def parse_members(body, struct):
    doc = []
    for line in body.split("\n"):
        s = line.strip()
        if s.startswith("///") and not s.startswith("///<"):
            doc.append(s[3:].strip())
            continue
        m = DECL.match(line)
        if m and m.group("type") not in ("return", "using", "template", "friend", "typedef"):
            text = " ".join(doc + ([m.group("trail")] if m.group("trail") else []))
            struct.members[m.group("name")] = (m.group("type"), text.strip())
        doc = []


def parse_enums(text, enums):
    for m in ENUM_NAMES.finditer(text):
        enums[m.group(1)] = re.findall(r'"([^"]*)"', m.group(2))


def load_sources():
    structs, enums = {}, {}
    for d in SOURCE_DIRS:
        for base, _, files in os.walk(os.path.join(ROOT, d)):
            for f in sorted(files):
                if f.endswith((".h", ".cpp")):
                    path = os.path.join(base, f)
                    text = open(path, encoding="utf-8").read()
                    parse_structs(text, os.path.relpath(path, ROOT), "", structs)
                    parse_enums(text, enums)
    return structs, enums


def inner_type(t):
    t = t.strip()
    m = re.match(r"(?:std::)?(?:vector|optional|array)<\s*([^,>]+(?:<[^>]*>)?)", t)
    return m.group(1).strip() if m else t


def resolve(type_name, context, structs, keys=None):
    """The struct a member's type names: of the structs whose qualified name ends like the type's
    (longest suffix first, the referencing struct's own scope first), the one whose keys match
    most of `keys` (the YAML section's), then one in the same file."""
    parts = inner_type(type_name).split("::")
    scopes = context.qualified.split("::")
    for n in range(len(parts), 0, -1):
        name = "::".join(parts[-n:])
        cands = []
        for k in range(len(scopes), -1, -1):  # Outer::Inner::name, Outer::name, name
            cands += [c for c in structs.get("::".join(scopes[:k] + [name]) if k else name, [])
                      if c.bindings and c not in cands]
        if cands:
            def score(c):
                bound = {key for key, _ in c.bindings if key}
                return (len(bound & set(keys or ())), c.path == context.path)
            return max(cands, key=score)
    return None


def fields(struct, structs, node):
    """(key, type, doc, struct of the value or None) of a struct's keys, flattened visitFields
    inlined; `node` is the YAML section the struct reads (it picks between same-named structs)."""
    out = []
    for key, member in struct.bindings:
        name = member.split(".")[-1]
        typ, doc = struct.members.get(name, ("", ""))
        value = node if key is None else (node.get(key) if isinstance(node, dict) else None)
        if isinstance(value, list) and value and isinstance(value[0], dict):
            value = value[0]
        sub = resolve(typ, struct, structs, value.keys() if isinstance(value, dict) else None) if typ else None
        if key is None:
            if sub:
                out.extend(fields(sub, structs, node))
            continue
        out.append((key, typ, doc, sub))
    return out


def fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "%.7g" % v
    if isinstance(v, list):
        if not v:
            return "[]"
        if all(not isinstance(x, (dict, list)) for x in v):
            return "[" + ", ".join(fmt_value(x) for x in v) + "]"
        return "(a list, see below)"
    if v is None or v == "":
        return '""'
    return str(v)


def unit_of(key):
    for suffix, unit in UNITS:
        if key.endswith(suffix):
            return unit
    return ""


def walk(node, struct, structs, enums, prefix, rows):
    known = {k: (t, d, s) for k, t, d, s in fields(struct, structs, node)} if struct else {}
    for key, value in node.items():
        path = prefix + key
        typ, doc, sub = known.get(key, ("", "", None))
        if isinstance(value, dict):
            rows.append((path, None, doc or (sub.doc if sub else "")))
            walk(value, sub, structs, enums, path + ".", rows)
            continue
        if isinstance(value, list) and value and isinstance(value[0], dict):
            rows.append((path, "(a list of maps)", doc or (sub.doc if sub else "")))
            walk(value[0], sub, structs, enums, path + "[].", rows)
            continue
        values = enums.get(inner_type(typ).split("::")[-1]) if typ else None
        if values:
            doc = (doc + " " if doc else "") + "One of: " + ", ".join("`%s`" % x for x in values) + "."
        rows.append((path, fmt_value(value), doc))


def effective(bin_dir, program, extra):
    cmd = [os.path.join(bin_dir, program), "--check"] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("config_reference: %s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()[-400:]))
    text = r.stdout if r.stdout.strip() else r.stderr  # world_sim and the monitor print on stderr
    start = text.find("name:")
    return yaml.safe_load(text[start:])


def generate(bin_dir):
    structs, enums = load_sources()
    rows, seen, readers = [], set(), {}
    for program, extra, root in PROCESSES:
        doc = effective(bin_dir, program, extra)
        root_struct = (structs.get(root) or [None])[0]
        if root_struct is None:
            sys.exit("config_reference: no struct %s in the sources" % root)
        for key in flatten(doc):
            readers.setdefault(key, []).append(program)
        mine = []
        walk(doc, root_struct, structs, enums, "", mine)
        for row in mine:
            if row[0] not in seen:
                seen.add(row[0])
                rows.append(row)
    return render(rows, readers)


def flatten(node, prefix=""):
    out = []
    for k, v in node.items():
        out.append(prefix + k)
        if isinstance(v, dict):
            out.extend(flatten(v, prefix + k + "."))
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            out.extend(flatten(v[0], prefix + k + "[]."))
    return out


def render(rows, readers):
    short = {"robot_agent": "robot", "world_sim": "sim", "monitor": "monitor", "murmur_launch": "launch"}
    lines = [
        "# Configuration reference",
        "",
        "Every key of a scenario file, with its default, unit and meaning. A scenario (YAML) sets",
        "only what differs from these defaults; `--set key=value` overrides one key on the command",
        "line of any program. Each program validates the sections it reads and names the key of",
        "any bad value; `murmur_launch --check -s S.yaml` checks a scenario in every program without",
        "starting a run, and `world_sim|robot_agent --id 1|monitor --check -s S.yaml` prints one",
        "program's effective configuration. \"Read by\" lists the programs that read a key (sim:",
        "world_sim, robot: robot_agent, launch: murmur_launch).",
        "",
        "This page is generated from the config structs by `deploy/docs/config_reference.py`: the",
        "defaults are what the programs print for the built-in defaults, the meanings are the",
        "structs' doc comments. Keys under `name[]` describe each element of a list of maps.",
        "",
    ]
    sections = []  # the top-level scalars first, as one section, then one per top-level map
    for path, default, doc in rows:
        top = path.split(".")[0] if ("." in path or default is None) else "top level"
        section = next((s for s in sections if s[0] == top), None)
        if section is None:
            section = (top, [])
            if top == "top level":
                sections.insert(0, section)
            else:
                sections.append(section)
        section[1].append((path, default, doc))
    lines.append("Sections: " + ", ".join("[`%s`](#%s)" % (t, t.replace(" ", "-")) if t != "top level" else
                                          "[top level](#top-level)" for t, _ in sections) + ".")
    lines.append("")
    for top, items in sections:
        lines += ["## %s" % top, ""]
        lines += ["| key | default | unit | read by | meaning |", "|---|---|---|---|---|"]
        for path, default, doc in items:
            who = ", ".join(short[p] for p in readers.get(path, []))
            shown = "" if default is None else "`%s`" % default.replace("|", "\\|")
            lines.append("| `%s` | %s | %s | %s | %s |" % (path, shown, unit_of(path.split(".")[-1]) if default else "", who,
                                                          doc.replace("|", "\\|")))
        lines.append("")
    return "\n".join(lines)


def main(argv):
    p = argparse.ArgumentParser(description="generate the configuration reference from the config structs")
    p.add_argument("--bin-dir", default=os.path.join(ROOT, "build", "bin"), help="where the programs are")
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "configuration.md"))
    p.add_argument("--check", action="store_true", help="compare with --out instead of writing it")
    p.add_argument("--missing", action="store_true", help="list the keys without a meaning")
    args = p.parse_args(argv)
    text = generate(args.bin_dir)
    if args.missing:
        for line in text.split("\n"):
            if line.startswith("| `") and line.rstrip().endswith("|  |"):
                print(line.split("|")[1].strip())
        return 0
    if args.check:
        missing = [line.split("|")[1].strip() for line in text.split("\n")
                   if line.startswith("| `") and line.rstrip().endswith("|  |")]
        if missing:
            print("config_reference: keys without a doc comment on their struct member: " + ", ".join(missing))
            return 1
        current = open(args.out, encoding="utf-8").read() if os.path.exists(args.out) else ""
        if current != text:
            print("config_reference: %s is not what the config structs give; regenerate it with "
                  "deploy/docs/config_reference.py" % os.path.relpath(args.out, ROOT))
            return 1
        print("config_reference: %s is up to date" % os.path.relpath(args.out, ROOT))
        return 0
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    print("config_reference: wrote %s (%d keys)" % (os.path.relpath(args.out, ROOT), text.count("\n| `")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
