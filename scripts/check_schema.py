#!/usr/bin/python3
"""Validates scenario files against scenarios/valvesim.schema.json with an independent
validator (python3-jsonschema), so the schema editors use agrees with the C++ loader.

usage: check_schema.py SCHEMA SCENARIO...
"""
import json
import sys

import jsonschema


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failed = 0
    for path in argv[2:]:
        with open(path) as f:
            doc = json.load(f)
        errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.path))
        for e in errors:
            pointer = "/" + "/".join(str(p) for p in e.path)
            print(f"{path}: {pointer}: {e.message}")
        failed += bool(errors)
        if not errors:
            print(f"{path}: ok")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
