links: [chest, r_hand]
exclude: [[chest, head]]
