#!/bin/bash
# Carry a suite's or sweep's finished runs to another machine (out/ does not survive a session):
#   tools/carry_runs.sh save OUT ARCHIVE      pack each run's result.json and mission.json under OUT
#   tools/carry_runs.sh restore ARCHIVE OUT   unpack them into OUT; the same command resumes there
# A resume takes a result only if its code, config, model and scenario digests are the command's,
# so an archive made on other code is refused by the suite, not silently reused.
set -euo pipefail
case "${1:-}" in
  save)
    out=$2 archive=$3
    (cd "$out" && find . -path '*/runs/*' \( -name result.json -o -name mission.json \) -print0 | sort -z | tar czf - --null -T -) > "$archive"
    echo "$(tar tzf "$archive" | grep -c result.json) runs packed into $archive ($(du -h "$archive" | cut -f1))"
    ;;
  restore)
    archive=$2 out=$3
    mkdir -p "$out"
    tar xzf "$archive" -C "$out"
    echo "$(tar tzf "$archive" | grep -c result.json) runs restored under $out"
    ;;
  *)
    echo "usage: $0 save OUT ARCHIVE | restore ARCHIVE OUT" >&2
    exit 2
    ;;
esac
