#!/usr/bin/env python3
"""Every dependency key of package.xml resolves with rosdep: it is a package released in the ROS Noetic
distribution or a rosdep base / python key with a binary on Debian bookworm or Ubuntu focal. The keys are checked
against a copy of the rosdistro entries kept in test/data/rosdep_base_subset.yaml (rosdep itself cannot reach its
sources here); an unknown key, a key without a Debian or Ubuntu binary and a malformed package.xml fail.

Run by ctest (catkin writes the JUnit result); by hand: /usr/bin/python3 test/unit/tools/test_rosdep_keys.py --text
"""
import os
import sys
import unittest
import xml.etree.ElementTree as ElementTree

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PACKAGE_XML = os.path.join(REPO, "package.xml")
ROSDISTRO_SUBSET = os.path.join(REPO, "test", "data", "rosdep_base_subset.yaml")
DEPENDENCY_TAGS = ("depend", "build_depend", "build_export_depend", "buildtool_depend", "buildtool_export_depend",
                   "exec_depend", "test_depend", "doc_depend")
# The platforms a key may resolve on: Debian 12 (this project's) and Ubuntu 20.04 (ROS Noetic's main platform).
PLATFORMS = (("debian", "bookworm"), ("ubuntu", "focal"))


def dependency_keys(package_xml_text):
    """(tag, key) of every dependency element of a package.xml, in file order; ValueError on malformed XML."""
    try:
        root = ElementTree.fromstring(package_xml_text)
    except ElementTree.ParseError as error:
        raise ValueError("package.xml: %s" % error)
    keys = []
    for element in root:
        if element.tag in DEPENDENCY_TAGS:
            key = (element.text or "").strip()
            if not key:
                raise ValueError("package.xml: an empty <%s> element" % element.tag)
            keys.append((element.tag, key))
    return keys


def resolve(entry, os_name, release):
    """The system packages a rosdep entry installs on os_name/release, or None when it has none there.
    An entry maps OS -> list, or OS -> {release or '*': list or null} (rosdep's base.yaml forms)."""
    by_os = entry.get(os_name)
    if isinstance(by_os, dict):
        by_os = by_os.get(release, by_os.get("*"))
    return by_os if isinstance(by_os, list) and by_os else None


def key_problem(key, rosdistro):
    """Why a key does not resolve (a message naming it), or None when it does."""
    if key in rosdistro["noetic_packages"]:
        return None
    entry = rosdistro["base"].get(key) or rosdistro["python"].get(key)
    if entry is None:
        return "package.xml key %s is neither a ROS Noetic package nor a rosdep base/python key" % key
    if not any(resolve(entry, os_name, release) for os_name, release in PLATFORMS):
        return "package.xml key %s has no binary on %s" % (
            key, " or ".join("%s %s" % platform for platform in PLATFORMS))
    return None


def problems(package_xml_text, rosdistro):
    return [p for p in (key_problem(key, rosdistro) for _, key in dependency_keys(package_xml_text)) if p]


def load_rosdistro_subset(path=ROSDISTRO_SUBSET):
    with open(path, encoding="utf-8") as f:
        subset = yaml.safe_load(f)
    for section in ("base", "python", "noetic_packages"):
        if not isinstance(subset.get(section), dict):
            raise ValueError("%s: no '%s' mapping" % (path, section))
    return subset


class RosdepKeysTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rosdistro = load_rosdistro_subset()
        with open(PACKAGE_XML, encoding="utf-8") as f:
            cls.package_xml = f.read()

    def package_with(self, dependency):
        return self.package_xml.replace("</package>", dependency + "\n</package>")

    def test_every_key_of_package_xml_resolves(self):
        self.assertEqual([], problems(self.package_xml, self.rosdistro))

    def test_package_xml_declares_the_core_libraries(self):
        keys = {key for _, key in dependency_keys(self.package_xml)}
        for key in ("libopencv-dev", "libopencv-contrib-dev", "eigen", "ompl", "libfcl-dev", "yaml-cpp", "tbb",
                    "nlohmann-json-dev", "cli11", "benchmark", "roscpp", "catkin"):
            self.assertIn(key, keys)

    def test_an_unknown_key_fails(self):
        self.assertEqual(["package.xml key opencv is neither a ROS Noetic package nor a rosdep base/python key"],
                         problems(self.package_with("<depend>opencv</depend>"), self.rosdistro))
        self.assertEqual(1, len(problems(self.package_with("<test_depend>google-benchmark</test_depend>"),
                                         self.rosdistro)))

    def test_a_key_without_a_debian_or_ubuntu_binary_fails(self):
        rosdistro = dict(self.rosdistro, base=dict(self.rosdistro["base"], only_on_fedora={"fedora": ["x-devel"]}))
        self.assertEqual(["package.xml key only_on_fedora has no binary on debian bookworm or ubuntu focal"],
                         problems(self.package_with("<build_depend>only_on_fedora</build_depend>"), rosdistro))

    def test_release_entries_resolve_as_rosdep_does(self):
        cli11 = self.rosdistro["base"]["cli11"]
        self.assertEqual(["libcli11-dev"], resolve(cli11, "debian", "bookworm"))
        self.assertIsNone(resolve(cli11, "ubuntu", "focal"))  # focal: null
        self.assertEqual(["libcli11-dev"], resolve(cli11, "ubuntu", "jammy"))  # '*'
        self.assertEqual(["nlohmann-json3-dev"], resolve(self.rosdistro["base"]["nlohmann-json-dev"], "debian",
                                                         "bookworm"))
        self.assertIsNone(resolve(self.rosdistro["base"]["benchmark"], "debian", "stretch"))

    def test_an_empty_or_malformed_package_xml_fails(self):
        with self.assertRaisesRegex(ValueError, "empty <depend>"):
            dependency_keys(self.package_with("<depend> </depend>"))
        with self.assertRaisesRegex(ValueError, "package.xml"):
            dependency_keys(self.package_xml.replace("</package>", ""))


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_rosdep_keys", "__main__")  # every test case of this file
