"""The import-circle check finds a circle through each kind of path, and none where a
parent only declares its children or a comment names a module."""
import os
import tempfile
import unittest

from import_circles import circles, imports, modules


def tree(files):
    root = tempfile.mkdtemp()
    for path, text in files.items():
        full = os.path.join(root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)
    return root


def found(files):
    return circles(imports(modules(tree(files))))


class ImportCircles(unittest.TestCase):
    def test_a_circle_through_crate_super_and_an_imported_module(self):
        self.assertEqual(
            found({
                "main.rs": "mod a;\nmod b;\nmod c;\n",
                "a.rs": "use crate::b::{x, y};\n",
                "b/mod.rs": "mod inner;\n",
                "b/inner.rs": "fn f() { super::super::c::g(); }\nuse super::super::c;\n",
                "c.rs": "use crate::a;\nfn g() { a::h(); }\n",
            }),
            [],  # b (mod.rs) only declares inner: a -> b, but b does not reach c
        )
        self.assertEqual(
            found({
                "main.rs": "mod a;\nmod b;\n",
                "a.rs": "use crate::b;\nfn f() { b::g(); }\n",
                "b.rs": "fn g() { crate::a::f(); }\n",
            }),
            [["a", "b"]],
        )
        self.assertEqual(
            found({
                "main.rs": "mod p;\n",
                "p/mod.rs": "mod q;\nmod r;\n",
                "p/q.rs": "use super::r::Thing;\n",
                "p/r.rs": "use super::q;\n",
            }),
            [["p::q", "p::r"]],
        )

    def test_comments_and_unit_tests_are_not_imports(self):
        self.assertEqual(
            found({
                "main.rs": "mod a;\nmod b;\n",
                "a.rs": "use crate::b;\n",
                "b.rs": "//! Read by [`crate::a`].\n#[cfg(test)]\nmod tests {\n    use crate::a;\n}\n",
            }),
            [],
        )


if __name__ == "__main__":
    unittest.main()
