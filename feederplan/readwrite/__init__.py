"""readwrite"""
