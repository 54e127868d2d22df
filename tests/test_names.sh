#!/bin/bash
# catch_discover_tests splits the listed names at ';' (a CMake list), so a test whose name has
# one is registered as fragments that match nothing and never runs: fail on any such name.
status=0
for exe in "$@"; do
    bad=$("$exe" --list-test-names-only | grep ';')
    if [ -n "$bad" ]; then
        echo "$exe: test names with ';' (ctest would never run them):"
        echo "$bad"
        status=1
    fi
done
exit $status
