#!/usr/bin/env python3
"""Generate C++ support code for the LCM types of package mc.

lcm-gen writes the encode/decode code; this script reads the same .lcm files and the
channel list and writes, into OUT_DIR/mc/:

  msg_check.hpp    wire_check(): walks an encoded message without allocating, so a
                   truncated, oversized or malformed buffer is rejected before decoding;
                   validate(): values of a decoded (or about to be published) message:
                   finite numbers, ranges, array sizes, unit quaternions.
  msg_testing.hpp  fill() and equal() for round-trip tests of every type.
  channels.hpp     channel names and their types, from config/channels.yaml.

Field annotations, written in the field's trailing // comment:
  @max N        integer: 0 <= value <= N; string: at most N bytes (default 256)
  @range A B    integer: A <= value <= B
  @unitquat     double[4]: a unit quaternion (norm within 1e-4 of 1)
Every integer used as an array length must carry @max or @range.

Usage: gen_msg_support.py OUT_DIR CHANNELS_YAML TYPE.lcm...
"""
import os
import re
import sys

import yaml

PRIMITIVES = {
    # lcm type: (C++ type, encoded size in bytes)
    "int8_t": ("int8_t", 1),
    "int16_t": ("int16_t", 2),
    "int32_t": ("int32_t", 4),
    "int64_t": ("int64_t", 8),
    "float": ("float", 4),
    "double": ("double", 8),
    "boolean": ("int8_t", 1),
    "byte": ("uint8_t", 1),
}
INTEGERS = {"int8_t", "int16_t", "int32_t", "int64_t"}
FLOATS = {"float", "double"}
DEFAULT_STRING_MAX = 256


class Field:
    def __init__(self, type_, name, dims, comment):
        self.type = type_
        self.name = name
        self.dims = dims  # list of str: integer literal or the name of an earlier field
        self.max = None
        self.min = None
        self.unitquat = "@unitquat" in comment
        m = re.search(r"@max\s+(\d+)", comment)
        if m:
            self.min, self.max = 0, int(m.group(1))
        m = re.search(r"@range\s+(-?\d+)\s+(-?\d+)", comment)
        if m:
            self.min, self.max = int(m.group(1)), int(m.group(2))
        if self.type == "string" and self.max is None:
            self.min, self.max = 0, DEFAULT_STRING_MAX

    @property
    def is_struct(self):
        return self.type not in PRIMITIVES and self.type != "string"

    @property
    def cpp_struct(self):
        return self.type.replace(".", "::")


class Struct:
    def __init__(self, name, fields):
        self.name = name
        self.fields = fields

    @property
    def is_message(self):
        return bool(self.fields) and self.fields[0].name == "utime" and self.fields[0].type == "int64_t"


def parse_lcm(path):
    text = open(path).read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    package = re.search(r"package\s+(\w+)\s*;", text).group(1)
    structs = []
    for sm in re.finditer(r"struct\s+(\w+)\s*\{(.*?)\}", text, flags=re.S):
        fields = []
        for line in sm.group(2).splitlines():
            code, _, comment = line.partition("//")
            code = code.strip()
            if not code or code.startswith("const "):
                continue
            fm = re.fullmatch(r"([\w.]+)\s+(\w+)\s*((?:\[\s*\w+\s*\])*)\s*;", code)
            if not fm:
                sys.exit(f"{path}: cannot parse field '{code}'")
            type_ = fm.group(1)
            if type_ not in PRIMITIVES and type_ != "string" and "." not in type_:
                type_ = f"{package}.{type_}"
            dims = re.findall(r"\[\s*(\w+)\s*\]", fm.group(3))
            fields.append(Field(type_, fm.group(2), dims, comment))
        structs.append(Struct(sm.group(1), fields))
    return package, structs


def check_dims(struct):
    names = {f.name: f for f in struct.fields}
    for f in struct.fields:
        for d in f.dims:
            if d.isdigit():
                continue
            if d not in names or names[d].type not in INTEGERS:
                sys.exit(f"{struct.name}.{f.name}: dimension '{d}' is not an integer field")
            if names[d].max is None:
                sys.exit(f"{struct.name}.{d}: length field needs @max or @range")


def var_dims(f):
    return [d for d in f.dims if not d.isdigit()]


def emit_loops(f, body, indent, prefix="m."):
    """Nested for loops over the field's dims; body gets the element expression."""
    out, idx, expr = [], [], f"{prefix}{f.name}"
    for k, d in enumerate(f.dims):
        i = f"i{k}"
        bound = d if d.isdigit() else f"{prefix}{d}"
        out.append(" " * indent + f"for (int {i} = 0; {i} < (int)({bound}); ++{i}) {{")
        idx.append(i)
        expr += f"[{i}]"
        indent += 2
    out += [" " * indent + line for line in body(expr, idx)]
    for _ in f.dims:
        indent -= 2
        out.append(" " * indent + "}")
    return out


def path_expr(f, idx):
    if not idx:
        return f'"{f.name}"'
    parts = " + ".join(f'"[" + std::to_string({i}) + "]"' for i in idx)
    return f'std::string("{f.name}") + {parts}'


# ---------------------------------------------------------------- wire_check
def gen_wire(struct, full):
    lines = [f"inline bool wire_{struct.name}(WireCursor& c) {{"]
    ints_needed = {d for f in struct.fields for d in var_dims(f)} | {
        f.name for f in struct.fields if f.type in INTEGERS and f.max is not None and not f.dims}
    for f in struct.fields:
        where = f'"{f.name}"'
        if not f.dims:
            lines += wire_element(f, "1", where, ints_needed, "  ")
            continue
        count_terms = []
        for d in f.dims:
            count_terms.append(d if d.isdigit() else f"(int64_t)v_{d}")
        count = " * ".join(count_terms)
        lines += wire_element(f, count, where, ints_needed, "  ")
    lines += ["  return true;", "}", ""]
    return lines


def wire_element(f, count, where, ints_needed, ind):
    out = []
    if f.type in PRIMITIVES:
        size = PRIMITIVES[f.type][1]
        if not f.dims and f.name in ints_needed:
            out.append(f"{ind}int64_t v_{f.name} = 0;")
            out.append(f"{ind}if (!c.read_int({size}, v_{f.name}, {where})) return false;")
            out.append(f"{ind}if (v_{f.name} < {f.min} || v_{f.name} > {f.max}) "
                       f"return c.fail({where}, \"= \" + std::to_string(v_{f.name}) + \" outside [{f.min}, {f.max}]\");")
        else:
            out.append(f"{ind}if (!c.skip((int64_t){size} * {count}, {where})) return false;")
    elif f.type == "string":
        out.append(f"{ind}for (int64_t k = 0; k < {count}; ++k)")
        out.append(f"{ind}  if (!c.string({f.max}, {where}, k)) return false;")
    else:
        out.append(f"{ind}for (int64_t k = 0; k < {count}; ++k)")
        out.append(f"{ind}  if (!wire_{f.type.split('.')[-1]}(c)) return c.nest({where}, {'k' if f.dims else '-1'});")
    return out


# ---------------------------------------------------------------- validate
def gen_validate(struct):
    s = struct.name
    lines = [f"inline bool validate_{s}(const mc::{s}& m, std::string& err) {{"]
    for f in struct.fields:
        # sizes of vectors must match their length fields (LCM's encode reads out of bounds otherwise)
        if var_dims(f):
            lines.append("  {")
            lines += size_checks(f, "    ")
            lines.append("  }")
        if f.type in INTEGERS and f.max is not None and not f.dims:
            lines.append(f"  if (m.{f.name} < {f.min} || m.{f.name} > {f.max}) "
                         f"return fail(err, \"{f.name}\", \"= \" + std::to_string(m.{f.name}) + \" outside [{f.min}, {f.max}]\");")
        elif f.type in FLOATS:
            if f.unitquat:
                lines.append(f"  if (!unit_quaternion(&m.{f.name}[0])) return fail(err, \"{f.name}\", \"is not a unit quaternion\");")
            lines += emit_loops(f, lambda e, idx, f=f: [
                f"if (!std::isfinite({e})) return fail(err, {path_expr(f, idx)}, \"is not finite\");"], 2)
        elif f.type == "string":
            lines += emit_loops(f, lambda e, idx, f=f: [
                f"if ({e}.size() > {f.max}) return fail(err, {path_expr(f, idx)}, \"is longer than {f.max} bytes\");"], 2)
        elif f.is_struct:
            name = f.type.split(".")[-1]
            lines += emit_loops(f, lambda e, idx, f=f, name=name: [
                f"if (!validate_{name}({e}, err)) return nest(err, {path_expr(f, idx)});"], 2)
    lines += ["  return true;", "}", ""]
    return lines


def size_checks(f, ind):
    """Checks that every level of a vector-valued array has the size its dimension says.
    lcm-gen makes every level a std::vector once any dimension is variable."""
    out, expr, opened = [], f"m.{f.name}", 0
    for k, d in enumerate(f.dims):
        bound = d if d.isdigit() else f"m.{d}"
        out.append(f"{ind}if ((int64_t){expr}.size() != (int64_t)({bound})) "
                   f"return fail(err, \"{f.name}\", \"has a level of \" + std::to_string({expr}.size()) + "
                   f"\" elements but {d} = \" + std::to_string({bound}));")
        if k + 1 < len(f.dims):
            out.append(f"{ind}for (const auto& e{k} : {expr}) {{")
            expr, ind, opened = f"e{k}", ind + "  ", opened + 1
    for _ in range(opened):
        ind = ind[:-2]
        out.append(f"{ind}}}")
    return out


# ---------------------------------------------------------------- fill / equal
def gen_fill(struct):
    s = struct.name
    lines = [f"inline void fill_{s}(mc::{s}& m, Filler& f, int depth) {{"]
    for f in struct.fields:
        if f.dims and var_dims(f):
            continue  # sized below, with their length fields
        lines += fill_field(f, struct, "  ")
    lines += ["}", ""]
    return lines


def fill_field(f, struct, ind):
    out = []
    names = {x.name: x for x in struct.fields}
    lengths_for = [x for x in struct.fields if f.name in var_dims(x)]
    if lengths_for:
        out.append(f"{ind}m.{f.name} = f.length({f.max}, depth);")
        for arr in lengths_for:
            out += fill_array(arr, ind)
        return out
    if f.dims:
        return fill_array(f, ind)
    out.append(f"{ind}" + fill_scalar(f, f"m.{f.name}", "f"))
    return out


def fill_array(f, ind):
    if var_dims(f) and any(not d.isdigit() for d in f.dims[1:]):
        sys.exit(f"{f.name}: only the outermost dimension may be variable")
    if f.unitquat:
        return [f"{ind}f.quaternion(&m.{f.name}[0]);"]
    if not var_dims(f):
        return emit_loops(f, lambda e, idx: [fill_scalar(f, e, "f")], len(ind))
    out, expr = [], f"m.{f.name}"
    for k, d in enumerate(f.dims):
        bound = d if d.isdigit() else f"m.{d}"
        out.append(f"{ind}{expr}.resize({bound});")
        out.append(f"{ind}for (int i{k} = 0; i{k} < (int)({bound}); ++i{k}) {{")
        expr, ind = f"{expr}[i{k}]", ind + "  "
    out.append(f"{ind}{fill_scalar(f, expr, 'f')}")
    for _ in f.dims:
        ind = ind[:-2]
        out.append(f"{ind}}}")
    return out


def fill_scalar(f, e, filler):
    if f.type in INTEGERS:
        lo, hi = (f.min, f.max) if f.max is not None else ("std::numeric_limits<%s>::min()" % f.type,
                                                           "std::numeric_limits<%s>::max()" % f.type)
        return f"{e} = ({PRIMITIVES[f.type][0]}){filler}.integer({lo}, {hi});"
    if f.type in FLOATS:
        return f"{e} = ({f.type}){filler}.real();"
    if f.type == "boolean":
        return f"{e} = (int8_t){filler}.integer(0, 1);"
    if f.type == "byte":
        return f"{e} = (uint8_t){filler}.integer(0, 255);"
    if f.type == "string":
        return f"{e} = {filler}.text({f.max}, depth);"
    return f"fill_{f.type.split('.')[-1]}({e}, {filler}, depth + 1);"


def gen_equal(struct):
    s = struct.name
    lines = [f"inline bool equal_{s}(const mc::{s}& a, const mc::{s}& b, std::string& diff) {{"]
    for f in struct.fields:
        if var_dims(f):
            lines.append(f"  if (a.{f.name}.size() != b.{f.name}.size()) return differ(diff, \"{f.name}\");")

        def body(e, idx, f=f):
            ea, eb = e, "b." + e[2:]
            if f.is_struct:
                return [f"if (!equal_{f.type.split('.')[-1]}({ea}, {eb}, diff)) return nest(diff, {path_expr(f, idx)});"]
            return [f"if (!({ea} == {eb})) return differ(diff, {path_expr(f, idx)});"]

        lines += emit_loops(f, body, 2, prefix="a.")
    lines += ["  return true;", "}", ""]
    return lines


# ---------------------------------------------------------------- summary
def gen_summary(struct):
    """One line of a message for logs: scalars and strings by value (long strings cut), vectors of
    up to four numbers as a tuple, other arrays by their length, nested structs field by field."""
    s = struct.name
    lines = [f"inline void summary_{s}(const mc::{s}& m, const std::string& prefix, std::string& out) {{"]
    for f in struct.fields:
        key = f'prefix + "{f.name}"'
        if f.dims:
            d = f.dims[0]
            if len(f.dims) == 1 and d.isdigit() and int(d) <= 4 and f.type in PRIMITIVES:
                lines.append(f'  out += " " + {key} + "=(";')
                lines.append(f'  for (int i = 0; i < {d}; ++i) out += (i ? ", " : "") + num(m.{f.name}[i]);')
                lines.append('  out += ")";')
            else:
                size = d if d.isdigit() else f"static_cast<long long>(m.{d})"
                lines.append(f'  out += " " + {key} + "[" + std::to_string({size}) + "]";')
        elif f.is_struct:
            lines.append(f'  summary_{f.type.split(".")[-1]}(m.{f.name}, {key} + ".", out);')
        elif f.type == "string":
            lines.append(f'  out += " " + {key} + "=" + quoted(m.{f.name});')
        else:
            lines.append(f'  out += " " + {key} + "=" + num(m.{f.name});')
    lines += ["}", ""]
    return lines


# ---------------------------------------------------------------- files
HEADER = "// Generated by lcmtypes/gen_msg_support.py from lcmtypes/*.lcm. Do not edit.\n#pragma once\n"


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path) and open(path).read() == text:
        return
    open(path, "w").write(text)


def main():
    out_dir, channels_yaml, lcm_files = sys.argv[1], sys.argv[2], sys.argv[3:]
    structs = []
    for p in sorted(lcm_files):
        pkg, ss = parse_lcm(p)
        if pkg != "mc":
            sys.exit(f"{p}: package must be mc")
        structs += ss
    by_name = {s.name: s for s in structs}
    for s in structs:
        check_dims(s)
    # dependency order: nested types first
    ordered, seen = [], set()

    def visit(s):
        if s.name in seen:
            return
        seen.add(s.name)
        for f in s.fields:
            if f.is_struct:
                visit(by_name[f.type.split(".")[-1]])
        ordered.append(s)

    for s in structs:
        visit(s)

    includes = "".join(f"#include \"mc/{s.name}.hpp\"\n" for s in ordered)
    tags = "".join(
        f"inline bool wire_check(Tag<mc::{s.name}>, const void* buf, size_t size, std::string& err) "
        f"{{ return wire_message(buf, size, mc::{s.name}::getHash(), err, wire_{s.name}); }}\n"
        f"inline bool validate(const mc::{s.name}& m, std::string& err) {{ return validate_{s.name}(m, err); }}\n"
        for s in ordered)
    check = [HEADER, "#include <cmath>\n#include <cstdint>\n#include <string>\n\n", includes,
             "#include \"mc/msg_check_base.hpp\"\n\nnamespace mc::msg {\nnamespace detail {\n\n"]
    for s in ordered:
        check += [l + "\n" for l in gen_wire(s, by_name)]
        check += [l + "\n" for l in gen_validate(s)]
    check.append("}  // namespace detail\n\nusing namespace detail;\n")
    check.append(tags)
    check.append("\n// The message types (those that start with utime): f(Tag<T>{}, \"mc.T\") for each.\n")
    check.append("template <class F>\ninline void for_each_message_type(F&& f) {\n")
    for s in ordered:
        if s.is_message:
            check.append(f"  f(Tag<mc::{s.name}>{{}}, \"mc.{s.name}\");\n")
    check.append("}\n\n// Every type, parts included.\ntemplate <class F>\ninline void for_each_type(F&& f) {\n")
    for s in ordered:
        check.append(f"  f(Tag<mc::{s.name}>{{}}, \"mc.{s.name}\");\n")
    check.append("}\n\n}  // namespace mc::msg\n")
    write(os.path.join(out_dir, "mc/msg_check.hpp"), "".join(check))

    testing = [HEADER, "#include <limits>\n#include <string>\n\n#include \"mc/msg_check.hpp\"\n"
               "#include \"mc/msg_testing_base.hpp\"\n\nnamespace mc::msg {\nnamespace detail {\n\n"]
    for s in ordered:
        testing += [l + "\n" for l in gen_fill(s)]
        testing += [l + "\n" for l in gen_equal(s)]
    testing.append("}  // namespace detail\n\n")
    for s in ordered:
        testing.append(f"inline void fill(mc::{s.name}& m, Filler& f) {{ detail::fill_{s.name}(m, f, 0); }}\n")
        testing.append(f"inline bool equal(const mc::{s.name}& a, const mc::{s.name}& b, std::string& diff) "
                       f"{{ return detail::equal_{s.name}(a, b, diff); }}\n")
    testing.append("\n}  // namespace mc::msg\n")
    write(os.path.join(out_dir, "mc/msg_testing.hpp"), "".join(testing))

    summary = [HEADER, "#include <cstdio>\n#include <string>\n#include <type_traits>\n\n", includes,
               "#include \"mc/msg_check.hpp\"\n\nnamespace mc::msg {\nnamespace detail {\n\n",
               "template <class T>\ninline std::string num(T v) {\n"
               "  if constexpr (std::is_floating_point_v<T>) {\n"
               "    char b[32];\n    std::snprintf(b, sizeof b, \"%.6g\", static_cast<double>(v));\n    return b;\n"
               "  } else {\n    return std::to_string(static_cast<long long>(v));\n  }\n}\n",
               "inline std::string quoted(const std::string& t) {\n"
               "  std::string q = \"\\\"\";\n"
               "  for (size_t i = 0; i < t.size() && i < 40; ++i) q += t[i] == '\\n' ? ' ' : t[i];\n"
               "  q += \"\\\"\";\n"
               "  if (t.size() > 40) q += \"(\" + std::to_string(t.size()) + \" chars)\";\n  return q;\n}\n\n"]
    for s in ordered:
        summary += [l + "\n" for l in gen_summary(s)]
    summary.append("}  // namespace detail\n\n// \" key=value\" pairs of a message, for one line of a log.\n")
    for s in ordered:
        summary.append(f"inline std::string summary(const mc::{s.name}& m) {{ std::string out; "
                       f"detail::summary_{s.name}(m, \"\", out); return out; }}\n")
    summary.append("\n}  // namespace mc::msg\n")
    write(os.path.join(out_dir, "mc/msg_summary.hpp"), "".join(summary))

    channels = yaml.safe_load(open(channels_yaml))
    ch = [HEADER, "#include <cstring>\n#include <string>\n\n#include \"mc/msg_check.hpp\"\n\n",
          "// Channel names of the pipeline, from config/channels.yaml.\nnamespace mc::channels {\n\n"]
    for name in channels:
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", name):
            sys.exit(f"{channels_yaml}: channel '{name}' is not UPPER_SNAKE")
        ch.append(f"inline constexpr const char* {name} = \"{name}\";\n")
    ch.append("\nstruct ChannelInfo {\n  const char* name;\n  const char* type;\n};\n\n")
    ch.append("inline constexpr ChannelInfo kAll[] = {\n")
    for name, info in channels.items():
        t = info["type"]
        if t.split(".")[-1] not in by_name or not by_name[t.split(".")[-1]].is_message:
            sys.exit(f"{channels_yaml}: channel {name} has unknown message type {t}")
        ch.append(f"    {{\"{name}\", \"{t}\"}},\n")
    ch.append("};\n\n// Calls f(mc::msg::Tag<T>{}) with the type of `channel`; returns false for unknown channels.\n")
    ch.append("template <class F>\ninline bool with_channel_type(const std::string& channel, F&& f) {\n")
    for name, info in channels.items():
        t = info["type"].replace(".", "::")
        ch.append(f"  if (channel == {name}) {{ f(mc::msg::Tag<{t}>{{}}); return true; }}\n")
    ch.append("  return false;\n}\n\n}  // namespace mc::channels\n")
    write(os.path.join(out_dir, "mc/channels.hpp"), "".join(ch))


if __name__ == "__main__":
    main()
