# Any listed function at any playable pixel (the hierarchical agent's env: skills trained with
# compass or grid actions and primitive moves all end as "function at pixel").
_target_: sc2hrl.envs.target_actions.targets
_partial_: true
functions: [Move_screen, Attack_screen]
