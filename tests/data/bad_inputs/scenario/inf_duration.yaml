duration: .inf
