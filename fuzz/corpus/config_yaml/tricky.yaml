a: [1, 2, x]
b: {c: &anchor 1, d: *anchor}
c: !!binary "aGVsbG8="
d: ~
"e": |
  multi
  line
