# Shared by the diagnosis cases (sourced after tests/lib/expect.sh):
# `expect_gain DIAGNOSIS.json` asserts that the held-out error falls and
# that the gain beats the noise's scatter.
expect_gain() {
  gain=$(sed -n 's/^  "gain": {\(.*\)},$/\1/p' "$1")
  before=$(echo "$gain" | sed 's/.*"holdout_rms_before": \([^,]*\),.*/\1/')
  after=$(echo "$gain" | sed 's/.*"holdout_rms_after": \([^,]*\),.*/\1/')
  noise=$(sed -n 's/^  "noise_rms": \([^,]*\),$/\1/p' "$1")
  expect "held-out error falls ($before -> $after)" \
    awk -v b="$before" -v a="$after" 'BEGIN { exit !(a < b) }'
  expect "the gain beats the noise ($noise)" \
    awk -v b="$before" -v a="$after" -v s="$noise" 'BEGIN { exit !(b * b - a * a > 0.1 * s * s) }'
}
