#!/usr/bin/env python3
"""Rewrite includes of plugin-core headers in tests, benchmarks and tools to the path form.

A plugin core exports the plugins/ folder (cmake/StrataPlugin.cmake), so code outside a plugin
writes `#include "grid_astar/astar.h"`. This turns `"astar.h"`, `<astar.h>` and
`"../grid_astar/astar.h"` into that form: a bare name goes to the one plugin that has the header,
or, when several have it, to the plugin the file belongs to (tests/plugins/<name>/,
bench/<name>/); a name found next to the file, or not in any plugin, is left alone. Idempotent.

Usage (from the repository's root): scripts/include_cores_by_path.py [FOLDER ...]
(default: tests bench tools). Prints the count and every include it could not decide.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^(\s*#\s*include\s*)([<"])([^">]+)([">])(.*)$')


def owning_plugin(path, plugins):
    parts = path.split(os.sep)
    for i, part in enumerate(parts[:-1]):
        if part in ('plugins', 'bench', 'tools') and parts[i + 1] in plugins:
            return parts[i + 1]
    return None


def path_form(path, name, plugins, unsure, where):
    """The path form of include `name` in file `path`, or None to leave it."""
    folder = os.path.dirname(path)
    if name.startswith('../'):
        if os.path.exists(os.path.join(folder, name)):
            target = os.path.relpath(os.path.normpath(os.path.join(folder, name)))
            parts = target.split(os.sep)
            return '/'.join(parts[1:]) if parts[0] == 'plugins' and len(parts) >= 3 else None
        parts = name.split('/')
        if len(parts) == 3 and parts[1] in plugins:  # resolved through a plugin's own folder
            return parts[1] + '/' + parts[2]
        return None
    if '/' in name or os.path.exists(os.path.join(folder, name)):
        return None
    holders = [p for p in plugins if os.path.exists(os.path.join('plugins', p, name))]
    if len(holders) == 1:
        return holders[0] + '/' + name
    own = owning_plugin(path, plugins)
    if own in holders:
        return own + '/' + name
    if holders:
        unsure.append(f'{where}: "{name}" is in {", ".join(holders)}')
    return None


def main():
    plugins = sorted(d for d in os.listdir('plugins') if os.path.isdir(os.path.join('plugins', d)))
    changed, unsure = 0, []
    for top in sys.argv[1:] or ['tests', 'bench', 'tools']:
        for folder, _, files in os.walk(top):
            for file in files:
                if not file.endswith(('.cpp', '.h')):
                    continue
                path = os.path.join(folder, file)
                lines = open(path).read().split('\n')
                out = []
                for number, line in enumerate(lines, 1):
                    m = INCLUDE.match(line)
                    if m:
                        bare_system = m.group(2) == '<' and os.path.exists('/usr/include/' + m.group(3))
                        new = None if bare_system else path_form(path, m.group(3), plugins, unsure,
                                                                 f'{path}:{number}')
                        if new:
                            line = f'{m.group(1)}"{new}"{m.group(5)}'
                            changed += 1
                    out.append(line)
                if out != lines:
                    open(path, 'w').write('\n'.join(out))
    print(f'{changed} includes rewritten (run clang-format on the files changed)')
    for u in unsure:
        print('not decided:', u)
    return 1 if unsure else 0


if __name__ == '__main__':
    sys.exit(main())
