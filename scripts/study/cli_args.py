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
