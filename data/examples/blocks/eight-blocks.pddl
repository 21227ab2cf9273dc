; The 8-block task of the UniDomain paper: one stack, top to bottom 1 5 7 6 2 8 4 3;
; goal: two stacks, top to bottom 1 3 5 7 and 2 4 6 8.
(define (problem eight-blocks)
  (:domain blocks)
  (:objects
    b1 b2 b3 b4 b5 b6 b7 b8 - block)
  (:init
    (clear b1)
    (handempty)
    (on b1 b5)
    (on b2 b8)
    (on b4 b3)
    (on b5 b7)
    (on b6 b2)
    (on b7 b6)
    (on b8 b4)
    (ontable b3))
  (:goal (and
    (on b1 b3)
    (on b2 b4)
    (on b3 b5)
    (on b4 b6)
    (on b5 b7)
    (on b6 b8)
    (ontable b7)
    (ontable b8))))
