"""Runs last (the file names sort it there): the suite wrote nothing into the source tree, ignored
files included. Its outputs go under pytest's temporary folders and the named caches outside the
tree (~/.cache/warp, ~/.cache/gelparticles)."""
from conftest import TREE_KEY, tree_state


def test_the_suite_leaves_the_source_tree_as_it_was(request):
    before = request.config.stash[TREE_KEY]
    after = tree_state()
    made = sorted(set(after) - set(before))
    gone = sorted(set(before) - set(after))
    changed = sorted(k for k in set(before) & set(after) if before[k] != after[k])
    assert not (made or gone or changed), {"made": made[:20], "removed": gone[:20], "changed": changed[:20]}
