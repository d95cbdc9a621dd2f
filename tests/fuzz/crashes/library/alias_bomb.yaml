robot:
  name: R
actions:
  - name: p
    primitive: true
  - name: b0
    steps: &s0 [p, p, p, p, p, p, p, p, p, p]
  - name: b1
    steps: &s1 [{retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}, {retry: *s0, attempts: 1}]
  - name: b2
    steps: &s2 [{retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}, {retry: *s1, attempts: 1}]
  - name: b3
    steps: &s3 [{retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}, {retry: *s2, attempts: 1}]
  - name: b4
    steps: &s4 [{retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}, {retry: *s3, attempts: 1}]
  - name: b5
    steps: &s5 [{retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}, {retry: *s4, attempts: 1}]
  - name: b6
    steps: &s6 [{retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}, {retry: *s5, attempts: 1}]
  - name: b7
    steps: &s7 [{retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}, {retry: *s6, attempts: 1}]
  - name: b8
    steps: &s8 [{retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}, {retry: *s7, attempts: 1}]
