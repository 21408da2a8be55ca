"""Which scene a prepared sample was made from: FILE.sample.origin holds the sha256 of the
scene file's bytes (and of the preparation's --set overrides, if any) and its path, written
when the preparation succeeds. A sweep (or the
accuracy map) that finds FILE.sample already there reuses it only when the scene it would
prepare it from is the same; a sample prepared from another scene (another K_n, another
sample size in the same folder) is refused by name, never mixed in. A sample with no origin
file (prepared before this check, or given ready-made) is taken as it is."""
import hashlib
import os


def fingerprint(scene, overrides=""):
    """sha256 of the scene's bytes, then of its overrides ("k=v,..."; none: the bytes alone)."""
    with open(scene, "rb") as f:
        h = hashlib.sha256(f.read())
    if overrides:
        h.update(("\n--set " + overrides).encode())
    return h.hexdigest()


def described(scene, overrides=""):
    """The scene's path and its overrides, as logs and messages name a preparation."""
    return os.path.abspath(scene) + (" --set " + overrides if overrides else "")


def origin_path(sample_file):
    return sample_file + ".origin"


def record(sample_file, scene, overrides=""):
    tmp = "%s.tmp%d" % (origin_path(sample_file), os.getpid())
    with open(tmp, "w") as f:
        f.write("%s  %s\n" % (fingerprint(scene, overrides), described(scene, overrides)))
    os.replace(tmp, origin_path(sample_file))


def mismatch(sample_file, scene, overrides=""):
    """None when FILE may be reused for SCENE, else why not (names both and what to do)."""
    path = origin_path(sample_file)
    if not (os.path.exists(sample_file) and os.path.exists(path)):
        return None
    with open(path) as f:
        fields = f.read().split(None, 1)
    kept = fields[0] if fields else ""
    if kept == fingerprint(scene, overrides):
        return None
    made_from = fields[1].strip() if len(fields) > 1 else "?"
    return ("%s was prepared from another scene (%s, sha256 %s…) than %s now gives; allowed: the "
            "same scene. Use a new output directory, or delete that sample (and its runs) to "
            "prepare it again" % (sample_file, made_from, kept[:12], described(scene, overrides)))
