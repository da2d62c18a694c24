"""The README stays short and the docs' links hold (issue #25, item 6).

README.md is the newcomer's page: at most ``README_MAX_LINES`` lines, linking every page of
``docs/``. Every relative link and image in README.md and docs/*.md points at a file that
exists, and every ``#anchor`` into a Markdown page names one of its headings (as GitHub
makes anchors from headings), so the links into docs/parameters.md, which
tools/parameter_docs.py writes from the declarations, break loudly when a heading there
changes. The README's drawing of the library names every
part of ``sk_tracking/`` and no arrow that ``test/test_layering.py`` forbids. Every
``sk_tracking.module.NAME`` the pages name still exists (read from the source, nothing
imported), so a module split cannot leave the docs pointing at the old place.
"""

import functools
import os
import re

import pytest

from test_layering import ALLOWED

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, 'docs')
README = os.path.join(ROOT, 'README.md')
#: The longest the README may be (issue #25: "a README of a few hundred lines").
README_MAX_LINES = 400

FENCE = re.compile(r'^ {0,3}(```|~~~).*?^ {0,3}\1[^\n]*$', re.M | re.S)
CODE_SPAN = re.compile(r'`[^`]*`')
#: ``[text](target)`` and ``![alt](target)``; the text may run over a line break.
LINK = re.compile(r'!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
HEADING = re.compile(r'^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$', re.M)


def pages():
    """README.md and every docs/*.md page, as paths."""
    return [README] + sorted(os.path.join(DOCS, name) for name in os.listdir(DOCS) if name.endswith('.md'))


@functools.lru_cache(maxsize=None)
def read(path):
    with open(path, encoding='utf-8') as f:
        return f.read()


def without_code(text):
    """``text`` without fenced blocks and code spans (links there are not links)."""
    return CODE_SPAN.sub('', FENCE.sub('', text))


def links(text):
    """Every link and image target of Markdown ``text``, in order."""
    return LINK.findall(without_code(text))


def slug(heading):
    """The anchor GitHub gives a heading: lower case, punctuation out, spaces to hyphens."""
    text = re.sub(r'\[([^\]]*)\]\([^)]*\)', r'\1', heading)
    text = re.sub(r'[^\w\- ]', '', text.replace('`', '').strip().lower())
    return text.replace(' ', '-')


@functools.lru_cache(maxsize=None)
def anchors(text):
    """The anchors of every heading of ``text`` (a repeated heading gets -1, -2, ...)."""
    seen = {}
    out = set()
    for _, heading in HEADING.findall(FENCE.sub('', text)):
        base = slug(heading)
        count = seen.get(base, 0)
        out.add(base if count == 0 else '%s-%d' % (base, count))
        seen[base] = count + 1
    return out


def relative(target):
    """False for links that leave the repository (http:, mailto:, ...)."""
    return not re.match(r'^[a-z][a-z0-9+.-]*:', target, re.I)


def resolve(page, target):
    """(file path, anchor) of a relative link ``target`` on ``page``."""
    path, _, anchor = target.partition('#')
    full = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
    return full, anchor


def broken_links(page):
    """One line per relative link of ``page`` whose file or anchor does not exist."""
    problems = []
    for target in links(read(page)):
        if not relative(target):
            continue
        full, anchor = resolve(page, target)
        if not os.path.exists(full):
            problems.append('%s: %s: no such file' % (os.path.relpath(page, ROOT), target))
        elif anchor and full.endswith('.md') and anchor not in anchors(read(full)):
            problems.append('%s: %s: no heading %s in %s' % (os.path.relpath(page, ROOT), target, anchor,
                                                            os.path.relpath(full, ROOT)))
    return problems


def test_the_readme_is_at_most_400_lines():
    n = len(read(README).splitlines())
    assert n <= README_MAX_LINES, 'README.md has %d lines, more than %d: move the detail to docs/' % (
        n, README_MAX_LINES)


def test_the_readme_links_every_docs_page():
    linked = {resolve(README, t)[0] for t in links(read(README)) if relative(t)}
    unlinked = [p for p in pages()[1:] if p not in linked]
    assert not unlinked, 'docs pages the README does not link: %s' % [os.path.relpath(p, ROOT) for p in unlinked]


@pytest.mark.parametrize('page', pages(), ids=lambda p: os.path.relpath(p, ROOT))
def test_every_relative_link_and_image_points_at_something_that_exists(page):
    problems = broken_links(page)
    assert not problems, '\n'.join(problems)


def test_the_pages_link_into_the_generated_parameter_tables():
    """The nodes' pages point at docs/parameters.md by anchor, and those anchors are its headings."""
    parameters = os.path.join(DOCS, 'parameters.md')
    into = [t for p in pages() for t in links(read(p))
            if relative(t) and resolve(p, t)[0] == parameters and resolve(p, t)[1]]
    assert into, 'no page links a node of docs/parameters.md by its anchor'


def house_entries(text):
    """{part: the text after its last arrow} of the README's "Inside the library" drawing."""
    section = text[text.index('### Inside the library'):]
    drawing = FENCE.search(section).group(0).splitlines()[1:-1]
    entries, parts = {}, ()
    for line in drawing:
        start = re.match(r'^  ((?:[a-z_]+(?:/|\.py)(?:, )?)+)', line)
        if start:
            parts = re.findall(r'([a-z_]+)(?:/|\.py)', start.group(1))
            entries.update((part, line) for part in parts)
        elif parts and re.match(r'^ {4,}\S', line):
            entries.update((part, entries[part] + ' ' + line.strip()) for part in parts)
    return {part: line.rsplit('─►', 1)[1] if '─►' in line else '' for part, line in entries.items()}


def test_the_readme_draws_every_part_of_the_library_and_only_allowed_arrows():
    entries = house_entries(read(README))
    package = os.path.join(ROOT, 'sk_tracking')
    parts = {name for name in os.listdir(package) if os.path.exists(os.path.join(package, name, '__init__.py'))}
    parts.add('nodes')
    assert parts <= set(entries), 'parts the README does not draw: %s' % sorted(parts - set(entries))
    wrong = []
    for part, arrow in entries.items():
        if part not in ALLOWED:
            continue  # scripts/: the programs, not a part of the library
        named = set(re.findall(r'[a-z_]+', arrow.split(', but')[0])) & set(ALLOWED)
        wrong += ['%s -> %s' % (part, target) for target in sorted(named - ALLOWED.get(part, set()))]
    assert not wrong, 'arrows test_layering.py does not allow: %s' % wrong


def stale_library_names(text):
    """The ``sk_tracking.a.b[.NAME]`` of ``text`` whose module or top-level NAME is gone."""
    package = os.path.join(ROOT, 'sk_tracking')
    stale = []
    for dotted in sorted(set(re.findall(r'(?<![/\w])sk_tracking(?:\.[A-Za-z_][A-Za-z0-9_]*)+', text))):
        parts = dotted.split('.')[1:]
        path, rest = package, list(parts)
        while rest and (os.path.isdir(os.path.join(path, rest[0])) or os.path.exists(os.path.join(path, rest[0] + '.py'))):
            path = os.path.join(path, rest.pop(0))
        if not rest:
            continue
        source = path + '.py'
        defined = os.path.exists(source) and re.search(
            r'^(?:class |def )?%s\b|^from \S+ import .*\b%s\b' % (rest[0], rest[0]), read(source), re.M)
        if not defined:
            stale.append(dotted)
    return stale


@pytest.mark.parametrize('page', pages(), ids=lambda p: os.path.relpath(p, ROOT))
def test_every_library_name_the_docs_give_exists(page):
    stale = stale_library_names(read(page))
    assert not stale, '%s names what the library no longer has: %s' % (os.path.relpath(page, ROOT), stale)


# ---- the checks themselves ----------------------------------------------------------------

def test_slugs_are_githubs():
    assert slug('`holistic_publisher.py`') == 'holistic_publisherpy'
    assert slug('People in RViz: skeleton markers and `body_<id>` frames') == \
        'people-in-rviz-skeleton-markers-and-body_id-frames'
    assert slug('Checking a model on a new person: evaluate') == 'checking-a-model-on-a-new-person-evaluate'
    assert anchors('# A\n\n## A\n```\n# not a heading\n```\n') == {'a', 'a-1'}


def test_a_moved_name_is_stale_and_a_present_one_is_not():
    assert stale_library_names('`sk_tracking.control.limits.LIMITS`, `sk_tracking.core.paths`') == []
    assert stale_library_names('`sk_tracking.control.robot_control.NO_SUCH_NAME`, `sk_tracking.nowhere.x`') == [
        'sk_tracking.control.robot_control.NO_SUCH_NAME', 'sk_tracking.nowhere.x']


def test_a_missing_file_a_missing_anchor_and_code_are_told_apart(tmp_path):
    (tmp_path / 'docs').mkdir()
    (tmp_path / 'docs' / 'other.md').write_text('# Other\n\n## Real heading\n')
    page = tmp_path / 'README.md'
    page.write_text('[a](docs/other.md#real-heading) [b](docs/other.md#gone) ![c](docs/none.png)\n'
                    '[d](https://example.org/x) `[e](nowhere.md)`\n```\n[f](nowhere.md)\n```\n'
                    '[g\nover a line](docs/missing.md)\n')
    problems = broken_links(str(page))
    assert len(problems) == 3, problems
    assert 'no heading gone' in problems[0] and 'none.png' in problems[1] and 'missing.md' in problems[2]
