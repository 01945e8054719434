"""docs/README.md indexes docs/: every file there is linked from it, and every relative
link on it names a file that exists (the index cannot go stale silently)."""

import os
import re

DOCS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs")
LINK = re.compile(r"\]\(([^)#]+)(?:#[^)]*)?\)")


def _index_links():
    with open(os.path.join(DOCS, "README.md")) as fh:
        return {m.group(1) for m in LINK.finditer(fh.read())}


def test_every_file_in_docs_is_listed_in_its_index():
    listed = _index_links()
    files = {f for f in os.listdir(DOCS) if os.path.isfile(os.path.join(DOCS, f)) and f != "README.md"}
    assert sorted(files - listed) == []


def test_every_link_of_the_index_resolves():
    missing = [link for link in _index_links()
               if "://" not in link and not os.path.exists(os.path.join(DOCS, link))]
    assert missing == []
