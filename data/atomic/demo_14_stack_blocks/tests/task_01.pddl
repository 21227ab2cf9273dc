(define (problem task-14)
  (:domain stack-blocks)
  (:objects
    red blue - block)
  (:init
    (handempty)
    (ontable red)
    (ontable blue)
    (clear red)
    (clear blue))
  (:goal (and (on red blue))))
