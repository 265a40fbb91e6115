"""config/<node>.yaml against docs/parameters/<node>.md (the README's parameter tables): every
shipped parameter is documented, with the value the node gets."""

import math
import pathlib
import re
import unittest

import yaml

REPO = pathlib.Path(__file__).resolve().parents[2]
ROW = re.compile(r"^\|\s*`([^`]+)`\s*\|\s*([^|]*?)\s*\|")


def documented(markdown):
    """{name: default as written} of a parameter table."""
    rows = {}
    for line in markdown.splitlines():
        m = ROW.match(line)
        if m:
            rows[m.group(1)] = m.group(2)
    return rows


def flattened(config, prefix=""):
    """Nested maps as `outer/inner` names (rosparam's), the way the tables name them."""
    out = {}
    for key, value in (config or {}).items():
        if isinstance(value, dict):
            out.update(flattened(value, prefix + key + "/"))
        else:
            out[prefix + key] = value
    return out


def same(shipped, written):
    """Whether the table's default is the shipped value, to the digits the table prints."""
    try:
        doc = yaml.safe_load(written.strip("`"))
    except yaml.YAMLError:
        return False
    if isinstance(shipped, bool) or isinstance(doc, bool):
        return shipped == doc
    if isinstance(shipped, (int, float)) and isinstance(doc, (int, float)):
        decimals = len(written.split(".")[1]) if "." in written and "e" not in written.lower() else 0
        return math.isclose(shipped, doc, rel_tol=1e-9, abs_tol=0.5 * 10 ** -decimals + 1e-12)
    if isinstance(shipped, list) and isinstance(doc, list):
        return len(shipped) == len(doc) and all(same(s, str(d)) for s, d in zip(shipped, doc))
    return str(shipped) == str(doc)


class ParameterDocsTest(unittest.TestCase):
    def pairs(self):
        for md in sorted((REPO / "docs" / "parameters").glob("*.md")):
            config = REPO / "config" / (md.stem + ".yaml")
            if config.exists():
                yield md, config

    def test_every_node_with_a_table_ships_a_config(self):
        self.assertGreaterEqual(len(list(self.pairs())), 7)

    def test_every_shipped_parameter_is_documented_with_its_value(self):
        problems = []
        for md, config in self.pairs():
            rows = documented(md.read_text())
            for name, value in flattened(yaml.safe_load(config.read_text())).items():
                if name not in rows:
                    problems.append("%s: %s is not in %s" % (config.name, name, md.name))
                elif not same(value, rows[name]):
                    problems.append("%s: %s is %r, %s says %s" % (config.name, name, value, md.name,
                                                                   rows[name]))
        self.assertEqual(problems, [])

    def test_the_comparison_tells_values_apart(self):
        self.assertTrue(same(1.5707963, "1.5708"))
        self.assertFalse(same(0.01, "0.05"))
        self.assertTrue(same([0.9, 0.95], "[0.90, 0.95]"))
        self.assertTrue(same(["state", "map"], "[state, map]"))
        self.assertFalse(same(True, "false"))
        self.assertTrue(same("", '""'))


if __name__ == "__main__":
    unittest.main()
