duration: 5
object: {type: strip, stiffness: .NaN}
