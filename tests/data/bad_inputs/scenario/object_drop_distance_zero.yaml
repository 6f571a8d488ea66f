duration: 5
object: {type: boxes, drop_distance: 0}
