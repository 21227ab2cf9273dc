"""Pretraining (stage 1b): one atomic domain per demonstration, learned in a closed loop; unify."""
