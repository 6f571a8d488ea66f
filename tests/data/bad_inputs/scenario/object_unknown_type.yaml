duration: 5
object: {type: rope}
