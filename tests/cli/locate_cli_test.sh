#!/usr/bin/env bash
# The swarmctl binary end to end: the demo input gives one fix per line; a stream with bad lines
# answers every line, continues past them, and exits 1; a missing file exits 2.
set -euo pipefail
swarmctl=$1
demo=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$("$swarmctl" locate --input "$demo" 2>/dev/null) || fail "demo input exited $?"
[[ $(wc -l <<<"$out") -eq $(grep -c . "$demo") ]] || fail "expected one output line per input line"
[[ $(grep -c '"ok":true' <<<"$out") -eq $(grep -c . "$demo") ]] || fail "every demo line should locate: $out"
grep -q '"id":"FY02-anonymous".*"assignment":{"s1":4,"s2":7}' <<<"$out" || fail "anonymous demo line: $out"

set +e
out=$(printf '%s\n' '{"id":1,' "$(head -1 "$demo")" '{"id":3,"angles":[]}' | "$swarmctl" locate 2>/tmp/locate_cli_err.$$)
rc=$?
set -e
err=$(cat /tmp/locate_cli_err.$$); rm -f /tmp/locate_cli_err.$$
[[ $rc -eq 1 ]] || fail "a stream with bad lines exits 1, got $rc"
[[ $(wc -l <<<"$out") -eq 3 ]] || fail "every line answered: $out"
sed -n 1p <<<"$out" | grep -q '"code":"invalid_json"' || fail "line 1 should be invalid_json: $out"
sed -n 2p <<<"$out" | grep -q '"ok":true' || fail "line 2 should still be located: $out"
sed -n 3p <<<"$out" | grep -q '"id":3,"ok":false' || fail "line 3 should be an error echoing its id: $out"
grep -q '3 line(s), 1 fix(es), 2 error(s)' <<<"$err" || fail "summary on stderr: $err"

set +e
"$swarmctl" locate --input /nonexistent/input.jsonl 2>/dev/null
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "missing input file exits 2, got $rc"

# A bad line is answered and counted, never the end of the stream: invalid UTF-8, deep nesting.
set +e
out=$(printf '{"id":1}\n\xff\n{"id":3}\n' | "$swarmctl" locate 2>/dev/null); rc=$?
set -e
[[ $rc -eq 1 ]] || fail "invalid UTF-8 line: exit 1 expected, got $rc"
[[ $(wc -l <<<"$out") -eq 3 ]] || fail "invalid UTF-8: every line answered: $out"
set +e
out=$(python3 -c "print('{\"id\":'+'['*50000+']'*50000+'}')" | "$swarmctl" locate 2>/dev/null); rc=$?
set -e
[[ $rc -eq 1 ]] || fail "deep nesting: exit 1 expected, got $rc"
grep -q '"code":"too_deep"' <<<"$out" || fail "deep nesting answered too_deep: $out"

# A directory is no input (not an empty one: exit 2); usage errors exit 2 (not CLI11's own 105-109).
set +e
"$swarmctl" locate --input / 2>/dev/null; rc=$?
set -e
[[ $rc -eq 2 ]] || fail "a directory as input exits 2, got $rc"
for args in "simulate /nonexistent --sigma-deg nan" "simulate --no-such-flag" "locate --input" "nosuchverb" \
            "run x --time-scale inf" "simulate x --runs 0"; do
  set +e
  # shellcheck disable=SC2086
  "$swarmctl" $args >/dev/null 2>&1; rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "usage error '$args' exits 2, got $rc"
done
"$swarmctl" --help >/dev/null || fail "--help exits 0"
echo "swarmctl locate CLI: ok"
