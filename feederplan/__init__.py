"""feederplan: sensorless part-orienting plans from push-stability diagrams."""
