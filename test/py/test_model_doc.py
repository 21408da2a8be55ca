"""docs/MODEL.md matches the code.

- Every `Code:` reference in docs/MODEL.md, `path: symbol, symbol`, names a file of the
  repository, and every symbol occurs in it as an identifier (for `A::b`, both `A` and
  `b` do).
- Every "docs/MODEL.md §N" (or §N.M) that the sources, scripts, tests, configs and docs
  cite is a numbered section heading of docs/MODEL.md.
- No file outside docs/ cites the model or style file by a bare name (the team's
  shared copies that users of the repository do not have): the model is docs/MODEL.md.

The checks are functions of the text, so the test also feeds them broken input to
show that each can fail.
"""
import os
import re
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.environ.get("RHIZODEM_SOURCE_DIR", os.path.normpath(os.path.join(HERE, "..", "..")))
DOC = os.path.join(REPO, *"docs/MODEL.md".split("/"))

# Where citations may appear: the repository's own text (not build outputs, not
# the study's generated run data).
SCAN_DIRS = ["src", "include", "scripts", "test", "bench", "config", "launch", "cmake", "msg", "docs"]
SCAN_FILES = ["README.md", "CMakeLists.txt", "package.xml", "nodelet_plugins.xml"]
SCAN_EXT = (".h", ".hpp", ".cpp", ".cc", ".py", ".md", ".yaml", ".yml", ".txt", ".cmake",
            ".launch", ".test", ".msg", ".xml", ".sh", "")
SKIP_DIRS = {".git", ".ws", "__pycache__", "figures"}
# The bench's output (git-ignored): cached beds, logs, and the worktree of an old
# commit that `scripts/rhizodem bench --root-vs` builds, whose text is that commit's.
SKIP_PATHS = {os.path.join("bench", "out")}

HEADING = re.compile(r"^#{1,6}\s+§(\d+(?:\.\d+)*)\s", re.M)
CODE_LINE = re.compile(r"^\s*(?:[-*]\s*)?\**Code:\**\s*(.+)$", re.M)
CODE_ITEM = re.compile(r"`([^`:]+?):\s*([^`]+)`")
CITATION = re.compile(r"docs/MODEL\.md((?:[\s,]*(?:and\s+)?§\d+(?:\.\d+)*)+)")
SECTION = re.compile(r"§(\d+(?:\.\d+)*)")
# The model or style file's name not preceded by "docs/" (the names are split so that
# this file does not cite them itself).
BARE_IN_PATH = re.compile(r"(?<!docs/)(?<![\w])(?:" + "MODEL" + "|" + "STYLE" + r")\.md")


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def sections(doc_text):
    """The numbered section headings ('3', '3.4', ...) of the model file."""
    return set(HEADING.findall(doc_text))


def code_references(doc_text):
    """[(line number, path, symbol)] of every `Code:` line's items."""
    refs = []
    for m in CODE_LINE.finditer(doc_text):
        line = doc_text.count("\n", 0, m.start()) + 1
        items = CODE_ITEM.findall(m.group(1))
        if not items:
            refs.append((line, None, m.group(1).strip()))
        for path, symbols in items:
            for sym in symbols.split(","):
                refs.append((line, path.strip(), sym.strip()))
    return refs


def bad_code_references(doc_text, repo):
    """Messages for references to missing files or symbols not in them."""
    bad, cache = [], {}
    for line, path, sym in code_references(doc_text):
        if path is None:
            bad.append("line %d: a Code: line without a `path: symbol` item: %r" % (line, sym))
            continue
        full = os.path.join(repo, path)
        if not os.path.isfile(full):
            bad.append("line %d: %s does not exist (symbol %s)" % (line, path, sym))
            continue
        text = cache.setdefault(full, read(full))
        parts = [p for p in sym.split("::") if p]
        if not parts or not all(re.fullmatch(r"[A-Za-z_]\w*", p) for p in parts):
            bad.append("line %d: %r is not a symbol name (in %s)" % (line, sym, path))
            continue
        missing = [p for p in parts if not re.search(r"\b%s\b" % re.escape(p), text)]
        if missing:
            bad.append("line %d: %s not found in %s" % (line, "::".join(missing), path))
    return bad


def cited_sections(text):
    """The sections a text cites as 'docs/MODEL.md §N[, §M ...]'."""
    out = []
    for m in CITATION.finditer(text):
        out.extend(SECTION.findall(m.group(1)))
    return out


def bare_citations(text):
    """Occurrences of the model or style file by a bare name (not docs/MODEL.md)."""
    return [m.group(0) for m in BARE_IN_PATH.finditer(text)]


def repo_text_files(repo):
    for name in SCAN_FILES:
        p = os.path.join(repo, name)
        if os.path.isfile(p):
            yield name
    for d in SCAN_DIRS:
        root = os.path.join(repo, d)
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = sorted(x for x in dirnames if x not in SKIP_DIRS and os.path.relpath(
                os.path.join(dirpath, x), repo) not in SKIP_PATHS)
            for f in sorted(filenames):
                if os.path.splitext(f)[1] in SCAN_EXT:
                    yield os.path.relpath(os.path.join(dirpath, f), repo)


class ModelDoc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.doc = read(DOC)
        cls.sections = sections(cls.doc)
        cls.files = {rel: read(os.path.join(REPO, rel)) for rel in repo_text_files(REPO)}

    def test_sections_are_numbered_and_unique(self):
        heads = HEADING.findall(self.doc)
        self.assertGreaterEqual(len(heads), 12, "too few numbered sections in docs/MODEL.md")
        dup = sorted({h for h in heads if heads.count(h) > 1})
        self.assertEqual(dup, [], "sections numbered twice")
        for h in heads:  # §4.2 needs §4
            parent = h.rsplit(".", 1)[0]
            self.assertIn(parent, self.sections, "§%s has no parent section" % h)

    def test_code_references_name_existing_files_and_symbols(self):
        refs = code_references(self.doc)
        self.assertGreaterEqual(len(refs), 50, "docs/MODEL.md has only %d Code: references" % len(refs))
        bad = bad_code_references(self.doc, REPO)
        self.assertEqual(bad, [], "\n" + "\n".join(bad))

    def test_cited_sections_exist(self):
        bad, n = [], 0
        for rel, text in self.files.items():
            for sec in cited_sections(text):
                n += 1
                if sec not in self.sections:
                    bad.append("%s cites docs/MODEL.md §%s, which is not a section" % (rel, sec))
        self.assertGreaterEqual(n, 20, "only %d citations of docs/MODEL.md found" % n)
        self.assertEqual(bad, [], "\n" + "\n".join(bad))

    def test_no_bare_model_or_style_citation_outside_docs(self):
        bad = []
        for rel, text in self.files.items():
            if rel.startswith("docs" + os.sep):
                continue
            for k, line in enumerate(text.splitlines(), 1):
                for hit in bare_citations(line):
                    bad.append("%s:%d: %s (cite docs/MODEL.md §N)" % (rel, k, hit))
        self.assertEqual(bad, [], "\n" + "\n".join(bad))

    # The checks can fail: each one on a broken input.

    def test_a_missing_symbol_or_file_is_reported(self):
        broken = ("## §1 A\n\nCode: `src/core/force_kernels.cpp: pairAndWallForces, noSuchKernel`; "
                  "`src/core/no_such_file.cpp: x`\n\nCode: src/core/force_kernels.cpp\n")
        bad = bad_code_references(broken, REPO)
        self.assertEqual(len(bad), 3, bad)
        self.assertIn("noSuchKernel", bad[0])
        self.assertIn("no_such_file.cpp", bad[1])
        self.assertIn("without", bad[2])

    def test_a_citation_of_a_missing_section_is_seen(self):
        secs = sections("## §1 A\n### §1.2 B\n")
        doc = "docs/MODEL" + ".md"  # split: this file's own citations are checked too
        cited = cited_sections("// see %s §1.2, §7 and %s §1" % (doc, doc))
        self.assertEqual(cited, ["1.2", "7", "1"])
        self.assertEqual([c for c in cited if c not in secs], ["7"])

    def test_a_bare_citation_is_seen(self):
        name = "MODEL" + ".md"
        self.assertEqual(bare_citations("// the law of %s §2" % name), [name])
        self.assertEqual(bare_citations("# (shared/%s)" % name), [name])
        self.assertEqual(bare_citations("// docs/%s §2" % name), [])
        self.assertEqual(bare_citations("// (" + "STYLE" + ".md)"), ["STYLE" + ".md"])


if __name__ == "__main__":
    unittest.main()
