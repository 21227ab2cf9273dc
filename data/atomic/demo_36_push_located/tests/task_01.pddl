(define (problem task-36)
  (:domain push-located)
  (:objects
    car - item
    start goal - spot)
  (:init
    (handempty)
    (located_at car start))
  (:goal (and (located_at car goal))))
