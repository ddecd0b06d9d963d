#!/usr/bin/env python3
"""Checks that tools/setup.sh installs every Debian package a build of Sinew read.

A fresh Debian 12 machine has only its base system (Priority: required, Essential) and
what tools/setup.sh installs, with --no-install-recommends. This check finds every file
the configure, the build and the tests take from the system, asks dpkg which package owns
it, and fails, naming the package and one file of it, when that package is neither in
setup.sh's list nor pulled in by it (Depends and Pre-Depends, recursively: what
apt-get install --no-install-recommends installs).

Files read from the system:
  - CMake package configuration files found at configure time (every *_DIR in
    CMakeCache.txt, Qt6OpenGL's among them when Qt6Charts asked for it);
  - programs and files found with find_program / find_file / find_library
    (FILEPATH entries in CMakeCache.txt: Xvfb and the window manager of the GUI's
    end-to-end tests, python3 modules the tests import, clang for the fuzz target);
  - headers named in the compiler's dependency files (*.o.d);
  - libraries on the link lines (link.txt: full paths and -l names).

Usage: tools/check-packages.py [--setup FILE] [--verbose] [BUILD_DIR]   (default: build)
Exit status: 0 when every package is installed by setup.sh, 1 when one is missing.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
LIB_DIRS = ['/usr/lib/x86_64-linux-gnu', '/usr/lib', '/lib/x86_64-linux-gnu', '/lib']


def listed_packages(setup_path):
    """The packages named on setup.sh's `apt-get install` command (with its continuations)."""
    text = open(setup_path).read()
    m = re.search(r'apt-get install((?:[^\n]*\\\n)*[^\n]*)', text)
    if not m:
        sys.exit(f'{setup_path}: no "apt-get install" command found')
    words = m.group(1).replace('\\\n', ' ').split()
    return {w for w in words if re.fullmatch(r'[a-z0-9][a-z0-9+.\-]+', w)}


def closure(packages):
    """Every package apt installs for these, without Recommends or Suggests."""
    if not packages:
        return set()
    out = subprocess.run(['apt-cache', 'depends', '--recurse', '--no-recommends',
                          '--no-suggests', '--no-conflicts', '--no-breaks', '--no-replaces',
                          '--no-enhances'] + sorted(packages),
                         capture_output=True, text=True, check=True).stdout
    names = set()
    for line in out.splitlines():
        s = line.strip()
        if not s:
            continue
        if not line.startswith(' '):
            names.add(s.strip('<>'))
        elif s.startswith(('Depends:', 'PreDepends:', '|Depends:', '|PreDepends:')):
            names.add(s.split(':', 1)[1].strip().strip('<>').split(':')[0])
        elif not s.endswith(':') and ':' not in s:
            names.add(s.strip('<>'))  # a provider of a virtual package
    return names


def base_system():
    """Packages every Debian system has: Priority required and Essential ones."""
    out = subprocess.run(['dpkg-query', '-W', '-f', '${Package}\t${Priority}\t${Essential}\n'],
                         capture_output=True, text=True, check=True).stdout
    base = set()
    for line in out.splitlines():
        name, priority, essential = (line.split('\t') + ['', ''])[:3]
        if priority == 'required' or essential == 'yes':
            base.add(name)
    return base


def resolve_library(name):
    for d in LIB_DIRS:
        for ext in ('.so', '.a'):
            p = os.path.join(d, f'lib{name}{ext}')
            if os.path.exists(p):
                return p
    return None


def files_read(build):
    """(file, why) pairs: every system file the configure, the build and the tests used."""
    files = {}
    cache = os.path.join(build, 'CMakeCache.txt')
    if not os.path.isfile(cache):
        sys.exit(f'{cache} not found: configure and build first (tools/build.sh)')
    for line in open(cache, errors='replace'):
        m = re.match(r'([A-Za-z0-9_.+-]+):(PATH|FILEPATH)=(/\S+)$', line.strip())
        if not m or not m.group(3).startswith(('/usr/', '/bin/', '/lib/')):
            continue
        name, kind, value = m.groups()
        if kind == 'FILEPATH' and os.path.isfile(value):
            files.setdefault(value, f'CMakeCache.txt {name}')
        elif kind == 'PATH' and name.endswith('_DIR') and os.path.isdir(value):
            package = name[:-4]
            for cfg in (f'{package}Config.cmake', f'{package.lower()}-config.cmake',
                        f'{package}-config.cmake'):
                if os.path.isfile(os.path.join(value, cfg)):
                    files.setdefault(os.path.join(value, cfg), f'CMakeCache.txt {name}')
                    break
    for dep in glob.glob(os.path.join(build, '**', '*.o.d'), recursive=True):
        for tok in open(dep, errors='replace').read().replace('\\\n', ' ').split():
            if tok.startswith('/usr/') and not tok.endswith(':'):
                files.setdefault(os.path.normpath(tok), 'included by ' + os.path.relpath(dep, build))
    for link in glob.glob(os.path.join(build, '**', 'link.txt'), recursive=True):
        why = 'linked by ' + os.path.relpath(os.path.dirname(link), build)
        for tok in open(link).read().split():
            if tok.startswith('/usr/') and re.search(r'\.(so(\.[0-9.]+)?|a)$', tok):
                files.setdefault(tok, why)
            elif tok.startswith('-l') and len(tok) > 2:
                p = resolve_library(tok[2:])
                if p:
                    files.setdefault(p, why)
    return files


def owners(paths):
    """dpkg -S for each path (trying the unmerged /lib, /bin spelling too)."""
    result = {}
    def ask(batch):
        out = subprocess.run(['dpkg', '-S'] + batch, capture_output=True, text=True).stdout
        for line in out.splitlines():
            if ': ' in line and not line.startswith('diversion'):
                pkgs, path = line.split(': ', 1)
                result.setdefault(path, set()).update(p.split(':')[0] for p in pkgs.split(', '))
    paths = sorted(paths)
    for i in range(0, len(paths), 200):
        ask(paths[i:i + 200])
    # Debian 12 merged /lib into /usr/lib; dpkg may know a file by either name, or by
    # its target when it is a symbolic link.
    alias = {}
    for p in paths:
        if p in result:
            continue
        for a in (re.sub(r'^/usr/(lib|bin|sbin)/', r'/\1/', p), os.path.realpath(p)):
            if a != p:
                alias[a] = p
    if alias:
        keys = sorted(alias)
        for i in range(0, len(keys), 200):
            ask(keys[i:i + 200])
        for a, p in alias.items():
            if a in result and p not in result:
                result[p] = result[a]
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('build', nargs='?', default='build', help='the build folder (default: build)')
    ap.add_argument('--setup', default=os.path.join(HERE, 'setup.sh'),
                    help='the set-up script whose package list is checked')
    ap.add_argument('--verbose', action='store_true', help='list every file and its package')
    args = ap.parse_args()

    listed = listed_packages(args.setup)
    installed = closure(listed) | base_system()
    installed |= closure(installed)
    files = files_read(args.build)
    owned = owners(files)

    missing = {}
    for path, why in sorted(files.items()):
        pkgs = owned.get(path)
        if args.verbose:
            print(f'{path}: {", ".join(sorted(pkgs)) if pkgs else "(no package)"}')
        if pkgs and not (pkgs & installed):
            for p in sorted(pkgs):
                missing.setdefault(p, (path, why))
    unowned = [p for p in files if p not in owned]
    print(f'{len(files)} system files read, {len(files) - len(unowned)} from Debian packages; '
          f'{len(listed)} packages in {os.path.relpath(args.setup)} install {len(installed)} '
          'with the base system')
    if missing:
        for p, (path, why) in sorted(missing.items()):
            print(f'MISSING {p}: not installed by {os.path.relpath(args.setup)}, yet the build '
                  f'read {path} ({why}); add {p} to its apt-get install list')
        return 1
    print('every package the build read is installed by ' + os.path.relpath(args.setup))
    return 0


if __name__ == '__main__':
    sys.exit(main())
