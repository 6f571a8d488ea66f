links: [chest, r_no_such_link]
min_chain_distance: 3
