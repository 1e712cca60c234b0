#!/usr/bin/env python3
"""Keeps the README a front door and the documentation reachable: README.md has at most 300 lines and every docs/
path it names outside code blocks exists; every relative link of README.md and of the pages under docs/ resolves; every node and tool
executable of CMakeLists.txt has its page (docs/nodes/NAME.md, docs/tools/NAME.md), linked from the README, and each
node page holds its parameter table between the markers the parameter generator rewrites.

Run by ctest (catkin writes the JUnit result); by hand: /usr/bin/python3 test/unit/tools/test_docs.py --text
"""
import os
import re
import shutil
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
MAX_README_LINES = 300

EXECUTABLE = re.compile(r"^\s*uav_add_(node|tool)\(\s*([A-Za-z0-9_]+)", re.MULTILINE)
LINK = re.compile(r"\]\(([^)\s]+)\)")
DOCS_PATH = re.compile(r"(?<![\w./-])(docs/[\w./-]*[\w/])")
FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
PAGE_DIRS = {"node": "nodes", "tool": "tools"}


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def executables(repo):
    """(kind, name) of every uav_add_node / uav_add_tool call of CMakeLists.txt, kind 'node' or 'tool'."""
    return EXECUTABLE.findall(read(os.path.join(repo, "CMakeLists.txt")))


def relative_links(markdown):
    """Targets of the Markdown links outside code blocks that point into the repository (no URL, no pure anchor),
    without their #anchor."""
    targets = []
    for target in LINK.findall(FENCE.sub("", markdown)):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue
        targets.append(target.split("#", 1)[0])
    return targets


def markdown_pages(repo):
    """README.md and every .md file under docs/, relative to the repository."""
    pages = ["README.md"]
    for root, _, files in os.walk(os.path.join(repo, "docs")):
        pages += [os.path.relpath(os.path.join(root, f), repo) for f in sorted(files) if f.endswith(".md")]
    return pages


def readme_length_problems(repo):
    lines = read(os.path.join(repo, "README.md")).count("\n")
    return ["README.md has %d lines, more than %d: move the detail into docs/" % (lines, MAX_README_LINES)] \
        if lines > MAX_README_LINES else []


def readme_docs_path_problems(repo):
    text = FENCE.sub("", read(os.path.join(repo, "README.md")))
    return ["README.md names %s, which does not exist" % path for path in sorted(set(DOCS_PATH.findall(text)))
            if not os.path.exists(os.path.join(repo, path))]


def dead_link_problems(repo):
    problems = []
    for page in markdown_pages(repo):
        here = os.path.dirname(os.path.join(repo, page))
        for target in relative_links(read(os.path.join(repo, page))):
            if target and not os.path.exists(os.path.normpath(os.path.join(here, target))):
                problems.append("%s links to %s, which does not exist" % (page, target))
    return problems


def page_of(kind, name):
    return "docs/%s/%s.md" % (PAGE_DIRS[kind], name)


def executable_page_problems(repo):
    readme_links = {os.path.normpath(t) for t in relative_links(read(os.path.join(repo, "README.md")))}
    problems = []
    for kind, name in executables(repo):
        page = page_of(kind, name)
        if not os.path.exists(os.path.join(repo, page)):
            problems.append("the %s %s of CMakeLists.txt has no page %s" % (kind, name, page))
        elif page not in readme_links:
            problems.append("README.md does not link %s" % page)
    return problems


def parameter_marker_problems(repo):
    problems = []
    for kind, name in executables(repo):
        page = page_of(kind, name)
        if kind != "node" or not os.path.exists(os.path.join(repo, page)):
            continue
        text = read(os.path.join(repo, page))
        begin = "<!-- parameters:begin %s -->" % name
        if text.count(begin) != 1 or text.count("<!-- parameters:end -->") != 1 or \
                text.index(begin) > text.index("<!-- parameters:end -->"):
            problems.append("%s needs exactly one '%s' ... '<!-- parameters:end -->' block" % (page, begin))
    return problems


class ShippedDocumentation(unittest.TestCase):
    """The repository's own README.md and docs/."""

    def test_readme_is_at_most_300_lines(self):
        self.assertEqual([], readme_length_problems(REPO))

    def test_every_docs_path_the_readme_names_exists(self):
        self.assertEqual([], readme_docs_path_problems(REPO))

    def test_every_relative_link_resolves(self):
        self.assertEqual([], dead_link_problems(REPO))

    def test_every_node_and_tool_has_a_page_linked_from_the_readme(self):
        kinds = {kind for kind, _ in executables(REPO)}
        self.assertEqual({"node", "tool"}, kinds, "CMakeLists.txt no longer declares nodes and tools as expected")
        self.assertEqual([], executable_page_problems(REPO))

    def test_every_node_page_has_its_parameter_table_markers(self):
        self.assertEqual([], parameter_marker_problems(REPO))


class ChecksCatchProblems(unittest.TestCase):
    """The checks on a small repository made to break each rule, so that a passing run means something."""

    def setUp(self):
        self.repo = tempfile.mkdtemp(prefix="test_docs_")
        os.makedirs(os.path.join(self.repo, "docs", "nodes"))
        os.makedirs(os.path.join(self.repo, "docs", "tools"))
        self.write("CMakeLists.txt", "uav_add_node(talker src/nodes/talker.cpp)\n"
                                     "  uav_add_tool(counter src/tools/counter.cpp)\n")
        self.write("docs/nodes/talker.md", "# talker\n<!-- parameters:begin talker -->\n<!-- parameters:end -->\n"
                                           "[back](../../README.md)\n")
        self.write("docs/tools/counter.md", "# counter\n")
        self.write("README.md", "[talker](docs/nodes/talker.md), [counter](docs/tools/counter.md#flags),\n"
                                "[site](https://example.org), [top](#top), `docs/tools/`\n"
                                "```\n[in code](docs/nowhere.md)\n```\n")

    def tearDown(self):
        shutil.rmtree(self.repo)

    def write(self, path, text):
        with open(os.path.join(self.repo, path), "w", encoding="utf-8") as f:
            f.write(text)

    def all_problems(self):
        return (readme_length_problems(self.repo) + readme_docs_path_problems(self.repo) +
                dead_link_problems(self.repo) + executable_page_problems(self.repo) +
                parameter_marker_problems(self.repo))

    def test_a_good_repository_passes(self):
        self.assertEqual([], self.all_problems())

    def test_a_long_readme_fails(self):
        self.write("README.md", read(os.path.join(self.repo, "README.md")) + "line\n" * MAX_README_LINES)
        self.assertEqual(1, len(readme_length_problems(self.repo)))

    def test_a_missing_docs_path_fails(self):
        self.write("README.md", read(os.path.join(self.repo, "README.md")) + "see docs/gone.md\n")
        self.assertEqual(["README.md names docs/gone.md, which does not exist"], readme_docs_path_problems(self.repo))

    def test_a_dead_link_in_a_docs_page_fails(self):
        self.write("docs/tools/counter.md", "# counter\n[next](../nodes/listener.md)\n")
        self.assertEqual(["docs/tools/counter.md links to ../nodes/listener.md, which does not exist"],
                         dead_link_problems(self.repo))

    def test_a_node_without_a_page_fails(self):
        self.write("CMakeLists.txt", read(os.path.join(self.repo, "CMakeLists.txt")) +
                   "uav_add_node(listener src/nodes/listener.cpp)\n")
        self.assertEqual(["the node listener of CMakeLists.txt has no page docs/nodes/listener.md"],
                         executable_page_problems(self.repo))

    def test_a_page_the_readme_does_not_link_fails(self):
        self.write("README.md", "[talker](docs/nodes/talker.md)\n")
        self.assertEqual(["README.md does not link docs/tools/counter.md"], executable_page_problems(self.repo))

    def test_a_node_page_without_its_markers_fails(self):
        self.write("docs/nodes/talker.md", "# talker\n<!-- parameters:begin listener -->\n<!-- parameters:end -->\n")
        self.assertEqual(1, len(parameter_marker_problems(self.repo)))


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_docs", "__main__")  # every test case of this file
