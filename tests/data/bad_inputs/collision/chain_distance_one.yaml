links: [chest, r_hand]
min_chain_distance: 1
exclude: []
