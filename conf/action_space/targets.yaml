# Any listed function at any playable pixel (the hierarchical agent's env: skills trained with
# compass or grid actions and primitive moves all end as "function at pixel").
_target_: sc2hrl.envs.options.targets
_partial_: true
functions: [Move_screen, Attack_screen]
# true: the commands also exist for one own unit alone, the units taking turns (a DSN array skill
# trained with action_space.per_unit=true answers those); the façade needs env.use_feature_units=true
unit_commands: false
