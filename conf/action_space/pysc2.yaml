# pysc2's full action space over SC2LE's observation (Vinyals et al. 2017): a function identifier
# (masked by available_actions) and one value per argument type, the screen and minimap as pixels;
# the observation is the chosen feature layers (categorical ones one-hot, scalars scaled), the
# player vector and the available functions (sc2hrl/envs/sc2le.py). Pair with agent=ppo network=sc2le
# (experiment=sc2le). env.observation and env.channels do not apply; the reward is the game's score.
_target_: sc2hrl.envs.options.pysc2
_partial_: true
screen_features: [player_relative, unit_type, selected, unit_hit_points_ratio, unit_density, visibility_map,
                  build_progress, buildable]
minimap_features: [player_relative, selected, visibility_map, camera]
