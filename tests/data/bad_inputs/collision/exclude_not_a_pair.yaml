links: [chest, r_hand]
min_chain_distance: 3
exclude: [[chest]]
