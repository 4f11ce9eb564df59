// Goal env: see goal_env.h
