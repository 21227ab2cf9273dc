; Sussman's anomaly: C on A, B on the table; goal A on B on C.
(define (problem sussman)
  (:domain blocks)
  (:objects
    a b c - block)
  (:init
    (clear b)
    (clear c)
    (handempty)
    (on c a)
    (ontable a)
    (ontable b))
  (:goal (and
    (on a b)
    (on b c))))
