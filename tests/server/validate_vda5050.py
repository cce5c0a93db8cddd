#!/usr/bin/env python3
"""Validates VDA 5050 messages against an official JSON schema.

usage: validate_vda5050.py SCHEMA MESSAGES

MESSAGES holds one JSON message per line. Prints each failure with its line
number and exits 1 if any message fails (2 if the files cannot be read).
"""
import json
import sys

import jsonschema


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    schema_path, messages_path = sys.argv[1], sys.argv[2]
    try:
        with open(schema_path, encoding="utf-8") as f:
            schema = json.load(f)
        with open(messages_path, encoding="utf-8") as f:
            lines = [line for line in f if line.strip()]
    except (OSError, json.JSONDecodeError) as e:
        print(f"validate_vda5050: {e}", file=sys.stderr)
        return 2
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failed = 0
    for number, line in enumerate(lines, 1):
        for error in validator.iter_errors(json.loads(line)):
            print(f"{messages_path}:{number}: {error.json_path}: {error.message}")
            failed += 1
    print(f"{len(lines)} messages, {failed} errors against {schema_path}")
    return 1 if failed or not lines else 0


if __name__ == "__main__":
    sys.exit(main())
