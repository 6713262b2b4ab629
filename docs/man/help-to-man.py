#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Write a man page from a program's --help, at build time.

The option tables in lib/cli print --help; the man pages are made from that
output, so a page can never list other options than the program accepts.

usage: help-to-man.py PROGRAM COMMAND VERSION OUTPUT
  PROGRAM  the built fracdamp (or fracdamp-mpi) executable
  COMMAND  a subcommand (sample, ensemble, ...), or "-" for the program itself
  VERSION  the package version for the page footer ("fracdamp 1.1.0")
  OUTPUT   the roff file to write

--help's layout, which this reads:
  usage: ...                        first line -> SYNOPSIS
  prose                             -> DESCRIPTION (until the first heading)
  Heading (optional aside):         -> a section (Options, Outputs, Commands)
    --name [ARG]  text              -> an entry; deeper-indented lines continue it
    name      text                  -> an entry of a Commands list
  Exit status: ...                  -> EXIT STATUS
  other prose after the options     -> NOTES
"""
import re
import subprocess
import sys


def roff_text(s):
    """Escape a line of text for roff: backslashes, dashes and leading dots."""
    s = s.replace("\\", "\\e").replace("-", "\\-")
    if s.startswith((".", "'")):
        s = "\\&" + s
    return s


def run(program, args):
    out = subprocess.run([program] + args, check=True, capture_output=True, text=True)
    return out.stdout


ENTRY = re.compile(r"^  (--[A-Za-z0-9][A-Za-z0-9-]*(?: [A-Z][A-Z0-9_]*)?)(?:\s{2,}(.*))?$")
COMMAND = re.compile(r"^  ([a-z][a-z0-9-]*)\s{2,}(.*)$")
HEADING = re.compile(r"^([A-Z][A-Za-z ]*?)(?: \((.*)\))?:$")


def parse(text):
    """Split --help into (usage, description lines, sections); a section is
    (title, aside, items) and an item a ("entry", tag, lines) or ("text", lines)."""
    lines = text.rstrip("\n").split("\n")
    usage = lines[0][len("usage: "):] if lines[0].startswith("usage: ") else lines[0]
    description, sections = [], []
    current = None
    for line in lines[1:]:
        heading = HEADING.match(line)
        if heading and heading.group(1) in ("Options", "Outputs", "Commands"):
            current = (heading.group(1), heading.group(2), [])
            sections.append(current)
            continue
        if line.startswith("Exit status:"):
            current = ("Exit status", None, [("text", [line[len("Exit status:"):].strip()])])
            sections.append(current)
            continue
        if current is None:
            description.append(line)
            continue
        title, _, items = current
        entry = ENTRY.match(line)
        command = COMMAND.match(line) if title == "Commands" else None
        if entry and title != "Exit status":
            items.append(("entry", entry.group(1), [entry.group(2) or ""]))
        elif command:
            items.append(("entry", command.group(1), [command.group(2)]))
        elif line.startswith("    ") and items and items[-1][0] == "entry":
            items[-1][2].append(line.strip())
        elif not line.startswith(" ") and title != "Exit status":
            # Prose after the list (defaults, grids, environment): notes.
            current = ("Notes", None, [("text", [line])])
            sections.append(current)
        elif items and items[-1][0] == "text":
            items[-1][1].append(line.strip())
        else:
            items.append(("text", [line.strip()]))
    return usage, description, sections


def page(program, command, version):
    top = run(program, ["--help"])
    if command == "-":
        help_text = top
        name = program.rsplit("/", 1)[-1]
        summary = help_text.split("\n")[1] if help_text.startswith("usage:") else ""
    else:
        help_text = run(program, [command, "--help"])
        base = program.rsplit("/", 1)[-1]
        name = base + "-" + command
        summary = ""
        for line in top.split("\n"):
            m = COMMAND.match(line)
            if m and m.group(1) == command:
                summary = m.group(2)
    usage, description, sections = parse(help_text)
    if not summary:
        summary = description[0] if description else name
    out = []
    out.append('.\\" Generated from "%s --help" by docs/man/help-to-man.py: edit the option tables, not this file.'
               % (name.replace("-", " ", 1) if command != "-" else name))
    out.append('.TH %s 1 "" "%s" "User Commands"' % (roff_text(name.upper()), roff_text(version)))
    out.append(".SH NAME")
    out.append("%s \\- %s" % (roff_text(name), roff_text(summary)))
    out.append(".SH SYNOPSIS")
    out.append(".nf")
    out.append(roff_text(usage))
    out.append(".fi")
    if description:
        out.append(".SH DESCRIPTION")
        out.extend(roff_text(line.strip()) for line in description if line.strip())
    for title, aside, items in sections:
        out.append(".SH %s" % ("OPTIONS" if title == "Options" else title.upper()))
        if aside:
            out.append(roff_text(aside[0].upper() + aside[1:] + ":"))
        for item in items:
            if item[0] == "entry":
                out.append(".TP")
                tag = item[1]
                if tag.startswith("--"):
                    flag, _, arg = tag.partition(" ")
                    out.append("\\fB%s\\fR%s" % (roff_text(flag), (" \\fI%s\\fR" % arg) if arg else ""))
                else:
                    out.append("\\fB%s\\fR" % roff_text(tag))
                body = [l for l in item[2] if l]
                # A line of bare names ("--out F  --pdf F ..."): keep it verbatim.
                out.extend(roff_text(l) for l in body)
            else:
                out.append(".PP")
                out.extend(roff_text(l) for l in item[1] if l)
    if command != "-":
        out.append(".SH SEE ALSO")
        out.append("\\fBfracdamp\\fR(1)")
    else:
        cmds = [it[1] for t, _, items in sections if t == "Commands" for it in items if it[0] == "entry"]
        out.append(".SH SEE ALSO")
        out.append(",\n".join("\\fB%s\\-%s\\fR(1)" % (name, c) for c in cmds))
    return "\n".join(out) + "\n"


def main():
    if len(sys.argv) != 5:
        sys.stderr.write("usage: help-to-man.py PROGRAM COMMAND|- VERSION OUTPUT\n")
        return 2
    program, command, version, output = sys.argv[1:]
    text = page(program, command, version)
    with open(output, "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
