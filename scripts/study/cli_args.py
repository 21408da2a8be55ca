"""Argument types shared by the sweep and accuracy command lines."""
import argparse


def positive_int(text):
    """argparse type: a whole number >= 1, else an error naming the value."""
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError("'%s' is not allowed: a whole number >= 1" % text)
    return v


def non_negative_float(text):
    """argparse type: a finite number >= 0, else an error naming the value."""
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not (0.0 <= v < float("inf")):
        raise argparse.ArgumentTypeError("'%s' is not allowed: a number of seconds >= 0" % text)
    return v


WORDS = {1: "one", 2: "two", 3: "three"}


def _need(at_least, noun):
    return "need at least %s %s%s" % (WORDS.get(at_least, at_least), noun, "s" if at_least > 1 else "")


def number_list(text, key, lo, hi, at_least, noun):
    """A comma list of numbers in (lo, hi], sorted, duplicates dropped; ValueError naming the
    option, the value and what is allowed otherwise."""
    try:
        vals = sorted({float(v) for v in text.split(",") if v.strip()})
    except ValueError:
        raise ValueError("%s %r: not a comma list of numbers" % (key, text))
    if len(vals) < at_least or not all(lo < v <= hi for v in vals):
        raise ValueError("%s %r: %s, each in (%g, %g]" % (key, text, _need(at_least, noun), lo, hi))
    return vals


def seed_list(text, key, at_least):
    """FIRST:LAST or a comma list of integers >= 0; ValueError naming the option, the value and
    what is allowed otherwise."""
    try:
        if ":" in text:
            a, b = (int(x) for x in text.split(":"))
            seeds = list(range(a, b + 1))
        else:
            seeds = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise ValueError("%s %r: FIRST:LAST or a comma list of integers" % (key, text))
    if len(seeds) < at_least or any(s < 0 for s in seeds):
        raise ValueError("%s %r: %s, each >= 0" % (key, text, _need(at_least, "seed")))
    return seeds
