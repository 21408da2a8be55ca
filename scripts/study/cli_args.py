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
